# rotor runtime: Eigen only, no GiNaC. Generated sources are compiled in from generated/.
file(GLOB ROTOR_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp)
file(GLOB ROTOR_GENERATED_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*/*.cpp)
# generated/<scheme>/multiblade_equations.cpp (the symbolic multiblade equations, docs/multiblade_symbolic.md) are
# compiled in like the blade equations, at the same flags; the runtime's multiblade analysis uses the rigid blade's
# fixed-frame M, C, K through the table of multiblade_registry.cpp below (analysis.multiblade_equations,
# docs/multiblade.md §2a).

# The registry of compiled schemes: one entry per generated/<scheme>/ folder.
file(GLOB ROTOR_SCHEME_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*)
set(_reg_includes "")
set(_reg_entries "")
set(_mb_includes "")
set(_mb_entries "")
foreach(dir ${ROTOR_SCHEME_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/blade_equations.hpp)
    get_filename_component(name ${dir} NAME)
    string(APPEND _reg_includes "#include \"${name}/blade_equations.hpp\"\n")
    string(APPEND _reg_entries "      &rotor::gen::${name}::equations(),\n")
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/multiblade_equations.hpp)
    get_filename_component(name ${dir} NAME)
    string(APPEND _mb_includes "#include \"${name}/multiblade_equations.hpp\"\n")
    string(APPEND _mb_entries "      ROTOR_MULTIBLADE_ENTRY(${name}),\n")
  endif()
endforeach()
set(ROTOR_MULTIBLADE_REGISTRY_CPP ${CMAKE_CURRENT_BINARY_DIR}/multiblade_registry.cpp)
file(CONFIGURE OUTPUT ${ROTOR_MULTIBLADE_REGISTRY_CPP} CONTENT "// Made by runtime/CMakeLists.txt from the generated/ folders.
#include \"rotor/multiblade_registry.hpp\"

#include <iterator>
${_mb_includes}
namespace rotor::gen {
const std::vector<MultibladeEquations>& all_multiblade_equations() {
  static const std::vector<MultibladeEquations> table{
${_mb_entries}  };
  return table;
}
}  // namespace rotor::gen
")
set(ROTOR_REGISTRY_CPP ${CMAKE_CURRENT_BINARY_DIR}/scheme_registry.cpp)
file(CONFIGURE OUTPUT ${ROTOR_REGISTRY_CPP} CONTENT "// Made by runtime/CMakeLists.txt from the generated/ folders.
#include \"rotor/scheme_registry.hpp\"
${_reg_includes}
namespace rotor::gen {
const std::vector<const SchemeEquations*>& all_schemes() {
  static const std::vector<const SchemeEquations*> table{
${_reg_entries}  };
  return table;
}
}  // namespace rotor::gen
")

# The generated equations: warnings are errors, never -ffast-math (docs/architecture.md §4).
add_library(rotor_generated INTERFACE)
if(ROTOR_GENERATED_SOURCES)
  add_library(rotor_generated_code STATIC ${ROTOR_GENERATED_SOURCES} ${ROTOR_REGISTRY_CPP} ${ROTOR_MULTIBLADE_REGISTRY_CPP})
  target_include_directories(rotor_generated_code PUBLIC ${PROJECT_SOURCE_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(rotor_generated_code PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(rotor_generated INTERFACE rotor_generated_code)
endif()
target_include_directories(rotor_generated INTERFACE ${PROJECT_SOURCE_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/include)

# nlohmann-json: the tracking state of a sweep (rotor/analysis/tracking.hpp) serialises itself.
find_package(nlohmann_json 3 REQUIRED)
# NLopt (Debian libnlopt-cxx-dev): the design optimiser's algorithms (rotor/control/optimise.hpp; docs/analysis.md §7).
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
# Boost.Odeint (header-only, libboost-dev): the shooting integrator and its verification (analysis/forward.cpp).
find_package(Boost 1.74 REQUIRED)
if(ROTOR_RUNTIME_SOURCES)
  add_library(rotor_runtime STATIC ${ROTOR_RUNTIME_SOURCES})
  target_compile_options(rotor_runtime PRIVATE ${ROTOR_WARNINGS})
  rotor_unity(rotor_runtime 8)
else()
  add_library(rotor_runtime INTERFACE)
endif()
get_target_property(_rt_type rotor_runtime TYPE)
if(_rt_type STREQUAL "INTERFACE_LIBRARY")
  target_include_directories(rotor_runtime INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/common)
  target_link_libraries(rotor_runtime INTERFACE rotor_generated Eigen3::Eigen fmt::fmt yaml-cpp nlohmann_json::nlohmann_json
                        PkgConfig::NLOPT Boost::headers)
else()
  target_include_directories(rotor_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/common)
  target_link_libraries(rotor_runtime PUBLIC rotor_generated Eigen3::Eigen fmt::fmt yaml-cpp nlohmann_json::nlohmann_json
                        PkgConfig::NLOPT Boost::headers)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
  # rotor_cli: every subcommand, its JSON documents and files (runtime/cli/*.cpp but main.cpp), linked by the `rotor`
  # executable and by the Python module (python/), so both give the same JSON from the same code.
  file(GLOB ROTOR_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
  list(REMOVE_ITEM ROTOR_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the model in a sweep's resume state (files.cpp)
  add_library(rotor_cli STATIC ${ROTOR_CLI_SOURCES})
  target_compile_options(rotor_cli PRIVATE ${ROTOR_WARNINGS})
  rotor_unity(rotor_cli 4)
  target_include_directories(rotor_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  target_link_libraries(rotor_cli PUBLIC rotor_runtime CLI11::CLI11 nlohmann_json::nlohmann_json OpenSSL::Crypto)
  if(ROTOR_MPI)
    find_package(MPI REQUIRED COMPONENTS C)  # the sweep's master/worker loop (cli/mpi.cpp, docs/mpi.md)
    target_link_libraries(rotor_cli PRIVATE MPI::MPI_C)
    target_compile_definitions(rotor_cli PRIVATE ROTOR_MPI)
  endif()
  add_executable(rotor ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
  target_compile_options(rotor PRIVATE ${ROTOR_WARNINGS})
  target_link_libraries(rotor PRIVATE rotor_cli)
endif()
