# Three libraries, each a set of folders of solver/remora/, and the solver binary:
#   remora_spec   spec/: what a scene means (the scene, its schemas, units, the ideal gas);
#   remora_files  files/: output directories published whole, and their SHA-256 sums;
#   remora_solver every other folder: the SPH scheme, its integration, gravity, the initial
#                 conditions, the measurements, HDF5 input and output, and the application.
# The campaign links the first two only.
set(EMBEDDED_SCHEMAS "${CMAKE_BINARY_DIR}/generated/embedded_schemas.cpp")
file(GLOB schema_files CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/schemas/*.schema.json")
add_custom_command(
  OUTPUT ${EMBEDDED_SCHEMAS}
  COMMAND ${CMAKE_COMMAND} -DSCHEMA_DIR=${CMAKE_SOURCE_DIR}/schemas -DOUTPUT=${EMBEDDED_SCHEMAS}
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  DEPENDS ${schema_files} ${CMAKE_SOURCE_DIR}/cmake/embed_schemas.cmake
  COMMENT "Embedding the JSON schemas")

# The sources of some folders of solver/remora/.
function(remora_sources variable)
  set(sources)
  foreach(folder ${ARGN})
    file(GLOB folder_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/remora/${folder}/*.cpp")
    list(APPEND sources ${folder_sources})
  endforeach()
  set(${variable} ${sources} PARENT_SCOPE)
endfunction()

remora_sources(spec_sources spec)
add_library(remora_spec STATIC ${spec_sources} ${EMBEDDED_SCHEMAS})
add_dependencies(remora_spec remora_version)
target_include_directories(remora_spec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                              ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(remora_spec PUBLIC nlohmann_json::nlohmann_json valijson)

remora_sources(files_sources files)
add_library(remora_files STATIC ${files_sources})
target_link_libraries(remora_files PUBLIC remora_spec)

remora_sources(solver_sources core sph integrate gravity ic measure analytic io app)
add_library(remora_solver STATIC ${solver_sources})
target_include_directories(remora_solver SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS} ${FFTW3_INCLUDE_DIR})
target_link_libraries(remora_solver PUBLIC remora_spec remora_files OpenMP::OpenMP_CXX
                                           Eigen3::Eigen ${HDF5_C_LIBRARIES} ${FFTW3_LIBRARY})

add_executable(solver main.cpp)
target_link_libraries(solver PRIVATE remora_solver CLI11::CLI11)
