# The cup example: symbolic EBL, rule-file errors, the explanation chain's
# slopes, config validation, and EBNN vs backprop with strong and weak theories.
ebnn_add_test(NAME test_cup
  SOURCES ebl_test.cpp rules_test.cpp prover_test.cpp config_test.cpp chain_test.cpp ebnn_test.cpp commands_test.cpp
  LIBS ebnn::cup)
if(TARGET ebnn-mlp)
  add_dependencies(test_cup ebnn-mlp)
endif()
