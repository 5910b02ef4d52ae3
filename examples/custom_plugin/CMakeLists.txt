# An outside plugin project: it knows contactid only through the installed
# package (configure with -DCMAKE_PREFIX_PATH=<contactid prefix>).
cmake_minimum_required(VERSION 3.25)
project(my_contactid_plugins LANGUAGES CXX)

find_package(contactid 0.1 REQUIRED)

# Builds build/plugins/contactid_plugin_tip_rim_on_table.so; `cmake --install`
# puts it in <prefix>/lib/contactid/plugins.
contactid_add_plugin(NAME tip_rim_on_table SOURCES tip_rim_on_table.cpp)
