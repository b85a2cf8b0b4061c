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

set(AQUAFEL_IDL_FILES mission vehicle guidance zones model status session)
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
  # Each file is generated in a folder of its own and only its own outputs are copied: an IDL
  # that #includes another (session -> vehicle) regenerates the included one too.
  set(_work ${_gen_root}/work/${name})
  add_custom_command(
    OUTPUT ${_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_work}
    COMMAND ${AQUAFEL_FASTDDSGEN} -typeobject -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${_work} ${_idl}
    COMMAND ${CMAKE_COMMAND} -E copy ${_work}/${name}.h ${_work}/${name}.cxx ${_work}/${name}PubSubTypes.h
            ${_work}/${name}PubSubTypes.cxx ${_work}/${name}TypeObject.h ${_work}/${name}TypeObject.cxx ${_gen_dir}
    DEPENDS ${_idl} ${CMAKE_CURRENT_SOURCE_DIR}/vehicle.idl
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
