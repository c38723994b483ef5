# issue 8: kernel/hk_rot (seed 6.2-6.9, catalogue models-ch6-13.md §1-2) and the attitude
# kinematics model models/attitude/quat_kin
hk_add_test(rot_lib SOURCES test_rot_lib.c BUILDS double float fixed)
hk_add_test(rot_kin SOURCES test_rot_kin.c BUILDS double float fixed)
# against Eigen 3.4 (host double): conventions of catalogue §1.10, linearisation poles
hk_add_eigen_test(rot_eig SOURCES test_rot_eig.cpp)
