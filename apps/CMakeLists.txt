# Thin command-line tools; the logic lives in libmmvo.
foreach(app mmvo_replay mmvo_eval mmvo_synth mmvo_bench mmvo_peer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${app}.cc)
    add_executable(${app} ${app}.cc)
    target_link_libraries(${app} PRIVATE mmvo::mmvo spdlog::spdlog)
    target_compile_options(${app} PRIVATE -Wall -Wextra -Wno-unused-parameter)
    install(TARGETS ${app} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
