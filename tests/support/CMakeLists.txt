# Code for tests and benchmarks only, never linked into the product: the backend's test card.
add_library(relume_test_support test_pattern.cpp)
target_include_directories(relume_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(relume_test_support PUBLIC relume_engine PRIVATE relume_warnings)
