cmake_minimum_required(VERSION 3.10)
project(replan_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)

file(GLOB MSG_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.msg)
add_message_files(FILES ${MSG_FILES})
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)

if(CATKIN_ENABLE_TESTING)
  find_package(roscpp REQUIRED)
  catkin_add_gtest(test_replan_msgs_serialization test/test_serialization.cpp)
  if(TARGET test_replan_msgs_serialization)
    add_dependencies(test_replan_msgs_serialization ${PROJECT_NAME}_generate_messages_cpp)
    target_include_directories(test_replan_msgs_serialization PRIVATE ${CATKIN_DEVEL_PREFIX}/include ${roscpp_INCLUDE_DIRS})
    target_link_libraries(test_replan_msgs_serialization ${roscpp_LIBRARIES} gtest_main)
    target_compile_options(test_replan_msgs_serialization PRIVATE -Wall -Wextra)
  endif()
endif()
