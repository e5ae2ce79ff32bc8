# The report and the study as pages (data in, HTML and SVG out), and the study's planning and
# shard merging. The style sheet is report/report.css, built into the library as a string.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report.css FLYPATH_REPORT_CSS)
set(css_header ${CMAKE_CURRENT_BINARY_DIR}/generated/report_css.h)
file(CONFIGURE OUTPUT ${css_header} CONTENT
"#pragma once\n// Generated from report/report.css by report/CMakeLists.txt.\nnamespace flypath {\ninline constexpr const char* kReportCss = R\"css(\n@FLYPATH_REPORT_CSS@)css\";\n}  // namespace flypath\n"
  @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report.css)

flypath_module(report
  SOURCES src/html.cpp src/scored_views.cpp src/charts.cpp src/top_view.cpp src/keyframe_card.cpp
          src/sections.cpp src/report.cpp src/study.cpp src/study_plan.cpp src/study_merge.cpp
  PUBLIC flypath::pipeline
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb fmt::fmt)
target_include_directories(flypath_report PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
