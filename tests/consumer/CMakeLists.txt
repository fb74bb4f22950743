# A project outside hrimpact's tree that uses only its installed package: the proof that
# find_package(hrimpact) + hrimpact::hrimpact work for a user.
cmake_minimum_required(VERSION 3.20)
project(hrimpact_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(hrimpact 0.1 REQUIRED)
add_executable(consumer ${EXAMPLE_SOURCE})
target_link_libraries(consumer PRIVATE hrimpact::hrimpact)
# Every public header at once, as a user who includes the umbrella header gets them.
add_executable(umbrella umbrella.cpp)
target_link_libraries(umbrella PRIVATE hrimpact::hrimpact)
