# The campaign manager: a library (grids, cache, runner, tables) and the campaign binary.
file(GLOB campaign_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/remora_campaign/*.cpp")
add_library(remora_campaign STATIC ${campaign_sources})
target_include_directories(remora_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(remora_campaign PRIVATE
  REMORA_CAMPAIGN_SPECS_DIR="${PROJECT_SOURCE_DIR}/study/campaigns"
  REMORA_STUDY_PRESETS_FILE="${PROJECT_SOURCE_DIR}/study/presets.json"
  REMORA_CAMPAIGN_TEMPLATES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/templates")
target_link_libraries(remora_campaign PUBLIC remora_spec remora_files SQLite::SQLite3)

add_executable(campaign main.cpp)
target_link_libraries(campaign PRIVATE remora_campaign CLI11::CLI11)
