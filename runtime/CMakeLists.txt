# rotor runtime: Eigen only, no GiNaC. Generated sources are compiled in from generated/.
file(GLOB ROTOR_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB ROTOR_GENERATED_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/generated/*/*.cpp)

add_library(rotor_generated STATIC ${ROTOR_GENERATED_SOURCES})
target_include_directories(rotor_generated PUBLIC ${PROJECT_SOURCE_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(rotor_generated PRIVATE -Wall -Wextra -Werror)
set_target_properties(rotor_generated PROPERTIES LINKER_LANGUAGE CXX)

add_library(rotor_runtime STATIC ${ROTOR_RUNTIME_SOURCES})
target_include_directories(rotor_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rotor_runtime PUBLIC rotor_generated Eigen3::Eigen fmt::fmt yaml-cpp)
target_compile_options(rotor_runtime PRIVATE ${ROTOR_WARNINGS})
set_target_properties(rotor_runtime PROPERTIES LINKER_LANGUAGE CXX)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
  file(GLOB ROTOR_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
  add_executable(rotor ${ROTOR_CLI_SOURCES})
  target_link_libraries(rotor PRIVATE rotor_runtime)
endif()
