# Tests of the motion safety check (plugins/epson/safety): every rule at and just past its boundary,
# non-finite and mis-sized input, the path sampling (a joint move that swings through the table), the
# limits' own checks, and that check_motion() allocates nothing (this binary counts operator new).
add_executable(test_robot_safety motion_safety_test.cpp ../allocation_counter.cpp)
target_include_directories(test_robot_safety PRIVATE ..)
target_link_libraries(test_robot_safety PRIVATE GTest::gtest_main GTest::gmock pipekit_robot_safety)
gtest_discover_tests(test_robot_safety)
# The counting operator new/delete pair malloc/free on purpose.
target_compile_options(test_robot_safety PRIVATE -Wno-mismatched-new-delete)
