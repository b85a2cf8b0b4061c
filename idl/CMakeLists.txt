# aquafel::idl — the wire contract. C++ types are generated from the .idl files at build time
# (fastddsgen 2.3.0, matching Fast DDS 2.9); the generated code lives in the build tree only.
# -typeobject: the DDS-SQL content filters (e.g. "learner = %0" on samples) need the types'
# TypeObjects, which the generated constructors register.
# Added from common/dds/CMakeLists.txt (guarded, so a second add_subdirectory is harmless).
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(AQUAFEL_FASTDDSGEN fastddsgen REQUIRED)

# Fast DDS target names in one place (they become fastdds / fastcdr in Fast DDS 3.x).
set(AQUAFEL_FASTDDS_TARGETS fastrtps fastcdr CACHE INTERNAL "Fast DDS link targets")

set(AQUAFEL_IDL_FILES mission vehicle guidance zones model status)
set(_gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(_gen_dir ${_gen_root}/aquafel_idl)
file(MAKE_DIRECTORY ${_gen_dir})  # fastddsgen exits 255 when -d does not exist

set(_idl_sources)
set(_idl_outputs)
foreach(name IN LISTS AQUAFEL_IDL_FILES)
  set(_idl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  list(APPEND _idl_sources ${_idl})
  set(_out ${_gen_dir}/${name}.h ${_gen_dir}/${name}.cxx
           ${_gen_dir}/${name}PubSubTypes.h ${_gen_dir}/${name}PubSubTypes.cxx
           ${_gen_dir}/${name}TypeObject.h ${_gen_dir}/${name}TypeObject.cxx)
  add_custom_command(
    OUTPUT ${_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
    COMMAND ${AQUAFEL_FASTDDSGEN} -typeobject -replace -d ${_gen_dir} ${_idl}
    DEPENDS ${_idl}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND _idl_outputs ${_out})
endforeach()

add_library(aquafel_idl STATIC ${_idl_outputs})
add_library(aquafel::idl ALIAS aquafel_idl)
set_target_properties(aquafel_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
# SYSTEM: the generated headers do not pass the project's warning flags.
target_include_directories(aquafel_idl SYSTEM PUBLIC ${_gen_root} PRIVATE ${_gen_dir})
target_link_libraries(aquafel_idl PUBLIC ${AQUAFEL_FASTDDS_TARGETS})
