# A method plug-in built against the installed sm7sim package alone:
#   cmake -S examples/method_plugin -B build-plugin -DCMAKE_PREFIX_PATH=<the package's prefix>
#   cmake --build build-plugin
#   sm7sim compare scenes/examples/minimal.yaml --plugin build-plugin/libmylab_methods.so \
#     --methods paper,mylab_recency,mylab_paper -o /tmp/mylab
cmake_minimum_required(VERSION 3.25)
project(mylab_methods LANGUAGES CXX)

find_package(sm7sim CONFIG REQUIRED)

add_library(mylab_methods MODULE recency_method.cpp)
target_link_libraries(mylab_methods PRIVATE sm7::method_sdk)
