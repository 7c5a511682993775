# Statistics of the summary: bootstrap intervals, medians, the Wilcoxon
# signed-rank test against reference values, paired comparisons, take-off
# counts and warnings in summary.json, the printed table and summary.csv.
ebnn_add_test(NAME test_stats SOURCES statistics_test.cpp summary_test.cpp)
if(TARGET ebnn_test_plugins)
  add_dependencies(test_stats ebnn_test_plugins)
endif()
