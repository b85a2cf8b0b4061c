# common/: the pure core (aquafel::core), file formats (aquafel::io), figures (aquafel::render),
# command lines (aquafel::cli).
add_subdirectory(core)
if(AQUAFEL_BUILD_APPS)
  add_subdirectory(cli)
  add_subdirectory(eval)
  add_subdirectory(io)
  add_subdirectory(render)
  add_subdirectory(dds)
  add_subdirectory(app)
endif()
