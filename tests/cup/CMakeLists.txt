# The cup example: symbolic EBL, rule-file errors, the explanation chain's
# slopes, config validation, EBNN vs backprop with strong and weak theories,
# and networks trained from the imperfect rule files.
ebnn_add_test(NAME test_cup
  SOURCES ebl_test.cpp rules_test.cpp prover_test.cpp config_test.cpp chain_test.cpp ebnn_test.cpp commands_test.cpp
    rules_theory_test.cpp paired_test.cpp
  LIBS ebnn::cup)
if(TARGET ebnn-mlp)
  add_dependencies(test_cup ebnn-mlp)
endif()
