# fzm-foxglove: a live bridge speaking the Foxglove WebSocket protocol
# (docs/foxglove.md). Part of the logger's area: it reads every catalogue
# topic as raw CDR with the logger's readers and decodes with its codec.
#   core/  fzm_foxglove_core  no DDS: protocol, channel table, WebSocket server (Boost.Beast), scene
#   dds/   fzm_foxglove_dds   the process: raw readers of every topic feeding the server and the scene
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

# The JSON Schemas of the scene channels, compiled in.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schemas/foxglove.SceneUpdate.json FZM_FOXGLOVE_SCENE_UPDATE_SCHEMA)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schemas/foxglove.PointCloud.json FZM_FOXGLOVE_POINT_CLOUD_SCHEMA)
string(STRIP "${FZM_FOXGLOVE_SCENE_UPDATE_SCHEMA}" FZM_FOXGLOVE_SCENE_UPDATE_SCHEMA)
string(STRIP "${FZM_FOXGLOVE_POINT_CLOUD_SCHEMA}" FZM_FOXGLOVE_POINT_CLOUD_SCHEMA)
configure_file(core/src/schemas.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/schemas.cpp @ONLY)

# The page served at `/` (web/: HTML, one script, one style sheet), compiled
# in; the files must not hold the raw string's delimiter `)fzmweb"`.
foreach(part HTML:index.html JS:app.js CSS:style.css)
  string(REPLACE ":" ";" part ${part})
  list(GET part 0 var)
  list(GET part 1 file)
  set(path ${CMAKE_CURRENT_SOURCE_DIR}/web/${file})
  file(READ ${path} FZM_FOXGLOVE_WEB_${var})
  if(FZM_FOXGLOVE_WEB_${var} MATCHES "\\)fzmweb\"")
    message(FATAL_ERROR "${path} holds the delimiter )fzmweb\"")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
endforeach()
configure_file(core/src/web.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/web.cpp @ONLY)

fzm_library(fzm_foxglove_core
  SOURCES core/src/protocol.cpp core/src/server.cpp core/src/scene.cpp core/src/channels.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/schemas.cpp ${CMAKE_CURRENT_BINARY_DIR}/web.cpp
  INCLUDE_DIRS core/include
  PUBLIC_LIBS fzm_logger_core fzm_config fzm_contract Boost::headers Threads::Threads)

fzm_library(fzm_foxglove_dds
  SOURCES dds/src/bridge.cpp
  INCLUDE_DIRS dds/include
  PUBLIC_LIBS fzm_foxglove_core fzm_logger_dds fzm_app)

fzm_executable(fzm-foxglove SOURCES main.cpp LIBS fzm_foxglove_dds)
