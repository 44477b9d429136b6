# python/: the `mocapdb` Python module, a thin pybind11 layer over the public C++ API.
#
# Built when pybind11 and the Python development files are found (Debian: pybind11-dev,
# python3-pybind11, python3-dev; numpy at run time), and never in a sanitizer or fuzz build:
# an ASan/UBSan-instrumented .so cannot be loaded by an uninstrumented python3.
#
# The interpreter is Debian's /usr/bin/python3 unless Python_EXECUTABLE says otherwise (another
# python3, e.g. pyenv's, may come first on PATH and has neither numpy nor these headers). The
# module is built as build/python/mocapdb.<abi>.so beside its stub mocapdb.pyi, so
# PYTHONPATH=build/python imports it from the build tree.
set(mocapdb_python_default OFF)
if(NOT MOCAPDB_SANITIZE AND NOT MOCAPDB_BUILD_FUZZ)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(mocapdb_python_default ON)
  endif()
endif()
option(MOCAPDB_BUILD_PYTHON "Build the Python module (needs pybind11; never with sanitizers)"
       ${mocapdb_python_default})
if(NOT MOCAPDB_BUILD_PYTHON)
  message(STATUS "mocapdb: Python module not built")
  return()
endif()
if(MOCAPDB_SANITIZE OR MOCAPDB_BUILD_FUZZ)
  message(FATAL_ERROR "MOCAPDB_BUILD_PYTHON cannot be used with MOCAPDB_SANITIZE or "
                      "MOCAPDB_BUILD_FUZZ: python3 cannot load an instrumented module")
endif()
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "MOCAPDB_BUILD_PYTHON needs pybind11 (scripts/install-deps)")
endif()

file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pybind11_add_module(mocapdb_python MODULE ${python_sources})
set_target_properties(mocapdb_python PROPERTIES OUTPUT_NAME mocapdb
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
mocapdb_warnings(mocapdb_python)
target_include_directories(mocapdb_python PRIVATE ${PROJECT_SOURCE_DIR})
# mocapdb.read reads FBX, glTF and Collada through the scene reader (Assimp) too.
target_link_libraries(mocapdb_python PRIVATE mocapdb mocapdb_scene_import ${CMAKE_DL_LIBS})
target_compile_definitions(mocapdb_python PRIVATE MOCAPDB_VERSION="${PROJECT_VERSION}")
configure_file(mocapdb.pyi ${CMAKE_CURRENT_BINARY_DIR}/mocapdb.pyi COPYONLY)
# The pure-Python submodules (mocapdb.torch): python/mocapdb/*.py, found through the module's
# __path__ (module.cc), the folder mocapdb/ beside it. It has no __init__.py, so it never shadows
# the extension module of the same name.
file(GLOB python_submodules CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mocapdb/*.py)
foreach(submodule ${python_submodules})
  get_filename_component(submodule_name ${submodule} NAME)
  configure_file(${submodule} ${CMAKE_CURRENT_BINARY_DIR}/mocapdb/${submodule_name} COPYONLY)
endforeach()
set(MOCAPDB_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "The interpreter of the module")

# Where `cmake --install` puts the module: a directory the interpreter searches for that
# prefix. Debian's python3 searches /usr/lib/python3/dist-packages and
# /usr/local/lib/python3.X/dist-packages; any other prefix needs PYTHONPATH set to
# ${prefix}/lib/python3.X/site-packages.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(mocapdb_python_dir_default lib/python3/dist-packages)
elseif(CMAKE_INSTALL_PREFIX STREQUAL "/usr/local")
  set(mocapdb_python_dir_default
      lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
else()
  set(mocapdb_python_dir_default
      lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
endif()
set(MOCAPDB_PYTHON_INSTALL_DIR ${mocapdb_python_dir_default} CACHE STRING
    "Where the Python module is installed, relative to the install prefix")
install(TARGETS mocapdb_python LIBRARY DESTINATION ${MOCAPDB_PYTHON_INSTALL_DIR})
install(FILES mocapdb.pyi DESTINATION ${MOCAPDB_PYTHON_INSTALL_DIR})
install(FILES ${python_submodules} DESTINATION ${MOCAPDB_PYTHON_INSTALL_DIR}/mocapdb)
