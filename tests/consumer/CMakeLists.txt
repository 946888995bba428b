# A program outside gesim's build that uses the installed package, as a user's project would
# (tests/consumer/install_test.cmake builds it against an installed prefix).
cmake_minimum_required(VERSION 3.25)
project(gesim_consumer LANGUAGES CXX)

find_package(gesim REQUIRED)
add_executable(four_bar_consumer four_bar_consumer.cc)
target_link_libraries(four_bar_consumer PRIVATE gesim::gesim)
