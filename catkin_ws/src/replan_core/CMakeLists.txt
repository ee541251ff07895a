cmake_minimum_required(VERSION 3.10)
project(replan_core)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# catkin only builds and exports the library: no ROS package is found here (the nodes live in replan_planner).
find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES replan_core
  DEPENDS EIGEN3 OMPL OCTOMAP
  CFG_EXTRAS replan_core-extras.cmake
)
include(cmake/replan_core-extras.cmake)

# The description package's source folder: the ROS-free tools find robot models there without rospack.
get_filename_component(REPLAN_DESCRIPTION_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../replan_description ABSOLUTE)

# ---- ROS-free core library: one folder per module under src/ (model, gait, environment, ...). ----
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(replan_core SHARED ${CORE_SOURCES})
target_include_directories(replan_core PUBLIC include)
target_include_directories(replan_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIR} ${OMPL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS}
                           ${urdfdom_INCLUDE_DIRS})
target_link_libraries(replan_core PUBLIC ${OMPL_LIBRARIES} fcl ${OCTOMAP_LIBRARIES} ${urdfdom_LIBRARIES} yaml-cpp
                      assimp::assimp Qhull::qhull_r Threads::Threads)
# Only the file that resolves robot names needs the source path; the other objects stay the same in any checkout.
set_source_files_properties(src/model/robot_config.cpp PROPERTIES
                            COMPILE_DEFINITIONS REPLAN_DESCRIPTION_DIR="${REPLAN_DESCRIPTION_DIR}")
target_compile_options(replan_core PRIVATE ${REPLAN_WARNINGS})

# ---- Command-line tools: tools/<name>.cpp -> replan_<name>, ROS-free. ----
file(GLOB TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
foreach(src ${TOOL_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(replan_${name} ${src})
  target_link_libraries(replan_${name} replan_core)
  target_compile_options(replan_${name} PRIVATE ${REPLAN_WARNINGS})
  install(TARGETS replan_${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

# ---- Benchmarks: benchmark/<name>.cpp -> bench_<name>, print JSON. Not tests. ----
replan_add_benchmarks(LINK replan_core DEFINITIONS REPLAN_DESCRIPTION_DIR="${REPLAN_DESCRIPTION_DIR}")

install(TARGETS replan_core LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/replan_core/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# ---- Tests: test/<module>/test_*.cpp -> one plain gtest executable each (no ROS); no rostests. ----
replan_add_tests(RECURSE LINK replan_core)
