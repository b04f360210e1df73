# The Python module (docs/python.md): formation._core from src/ and the
# package around it in formation/. In the build tree it is importable with
# PYTHONPATH=BUILD/python; installed, from FORMATION_PYTHON_DIR.
set(PYBIND11_FINDPYTHON ON)
# Debian's interpreter, the one Debian's numpy is for, when there is one;
# not whichever python3 comes first on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
# The interpreter the tests import the module into.
set(FORMATION_PYTHON_INTERPRETER ${Python_EXECUTABLE} PARENT_SCOPE)

set(package_dir ${PROJECT_BINARY_DIR}/python/formation)
pybind11_add_module(formation_python MODULE src/module.cpp src/python_controller.cpp ${build_info})
add_dependencies(formation_python formation_build_info)
set_target_properties(formation_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_include_directories(formation_python PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(formation_python PRIVATE formation::run formation::study fmt::fmt)

# The package's Python files, and where it finds the bundled scenarios: the
# source tree's from the build tree, PREFIX/share/formation's installed.
set(package_sources __init__.py)
foreach(f ${package_sources})
  configure_file(formation/${f} ${package_dir}/${f} COPYONLY)
endforeach()
file(WRITE ${package_dir}/_paths.py
  "# Written by python/CMakeLists.txt for the build tree.\nSCENARIOS = r'${PROJECT_SOURCE_DIR}/scenarios'\n")

# Debian's python3 looks in /usr/local/lib/python3.X/dist-packages, the
# default prefix's; another prefix needs PYTHONPATH (docs/python.md).
set(FORMATION_PYTHON_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages" CACHE STRING
  "Where the Python package is installed, under the prefix")
file(RELATIVE_PATH scenarios_from_package ${CMAKE_INSTALL_PREFIX}/${FORMATION_PYTHON_DIR}/formation
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/formation/scenarios)
file(WRITE ${PROJECT_BINARY_DIR}/python/installed_paths.py
  "# Written by python/CMakeLists.txt for an installed package.\nimport os\nSCENARIOS = os.path.join(os.path.dirname(__file__), r'${scenarios_from_package}')\n")
install(TARGETS formation_python LIBRARY DESTINATION ${FORMATION_PYTHON_DIR}/formation)
install(FILES formation/__init__.py DESTINATION ${FORMATION_PYTHON_DIR}/formation)
install(FILES ${PROJECT_BINARY_DIR}/python/installed_paths.py DESTINATION ${FORMATION_PYTHON_DIR}/formation
  RENAME _paths.py)
