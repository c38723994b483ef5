# the induction motor (E21, stator-frame ab model), its electrical part and the rotating supply
hk_add_test(test_m_induction SOURCES test_induction.c BUILDS double float fixed)
hk_add_eigen_test(test_m_induction_eig SOURCES test_induction_eig.cpp)
