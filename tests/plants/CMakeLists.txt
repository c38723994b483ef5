# the built-in plants (models/plants): every plant runs in every build, the servo's closed-form
# steady state and its agreement with the continuous LuGre model, the induction drive's torque
# balance, and each plant's cross-build trace against the double reference
hk_add_test(test_plants SOURCES test_plants.c BUILDS double float fixed)
