# the built-in plants (models/plants): every plant runs in every build, the servo's closed-form
# steady state and its agreement with the continuous LuGre model, the induction drive's torque
# balance, and each plant's cross-build trace against the double reference
hk_add_test(test_plants SOURCES test_plants.c BUILDS double float fixed)
# the hydraulic plants (issue 7): accuracy of the default rosenbrock2 step against a fine RK4
# reference, RK4's instability at the same step, the float build against the double, and the
# fixed build's refusal (scenarios shared with tools/bench/hyd_steps)
hk_add_test(test_hyd_plants SOURCES test_hyd_plants.c hyd_scenario.c BUILDS double float fixed)
