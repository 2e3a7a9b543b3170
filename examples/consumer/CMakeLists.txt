# A project of its own on the installed workcell (README, "Use it as a library"):
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX && build-consumer/consumer
# scripts/install-test builds and runs it against a fresh prefix.
cmake_minimum_required(VERSION 3.25)
project(workcell_consumer LANGUAGES CXX)

find_package(workcell 0.1 CONFIG REQUIRED)

add_executable(consumer main.cpp)
# The modules it uses; their own dependencies (Eigen, fmt, toml++, …) come with them.
target_link_libraries(consumer PRIVATE workcell::robot workcell::sim)
target_compile_definitions(consumer PRIVATE INSTALLED_DATA_DIR="${workcell_DATA_DIR}")
