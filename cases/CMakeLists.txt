# vepro_cases: the five thesis cases' data: the pocketing plans of the Rabbit and Flower drawings, the Sphere,
# Bottle and Handset finishing curves, their tables as CSV; vepro_gen_cases writes them all.
add_library(vepro_cases STATIC pocketing.cpp finishing.cpp case_files.cpp)
target_include_directories(vepro_cases PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vepro_cases PUBLIC vepro_drawing)

# Writes every case's data files into one folder; finds the SVG drawings in examples/cases by default.
add_executable(vepro_gen_cases gen_cases.cpp)
target_link_libraries(vepro_gen_cases PRIVATE vepro_cases vepro_export CLI11::CLI11)
target_compile_definitions(vepro_gen_cases PRIVATE VEPRO_CASES_DRAWINGS="${PROJECT_SOURCE_DIR}/examples/cases")
