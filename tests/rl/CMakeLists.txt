# EBNN reinforcement learning: Eq. 4 targets, Eq. 7 slopes vs finite
# differences, experiment configs, determinism, and learning with the real
# plugins (mlp, nearest, simworld; xavier for a world without true derivatives).
ebnn_add_test(NAME test_rl SOURCES
  td_targets_test.cpp
  slopes_test.cpp
  config_test.cpp
  domain_theory_test.cpp
  determinism_test.cpp
  learning_test.cpp
  q_function_test.cpp
  q_gradients_test.cpp
  conditions_test.cpp
  exploration_diagnostics_test.cpp
  tuned_baseline_test.cpp
  oracle_test.cpp
  slope_diagnostics_test.cpp
  transfer_test.cpp)
foreach(dep ebnn_test_plugins ebnn-mlp ebnn-nearest ebnn-simworld ebnn-xavier)
  if(TARGET ${dep})
    add_dependencies(test_rl ${dep})
  endif()
endforeach()
