# Writes version.h with the current commit at every build (not only at configure time), so a result never
# records a stale commit. configure_file leaves the file untouched when nothing changed, so nothing rebuilds.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE C3REG_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT C3REG_GIT_COMMIT)
  set(C3REG_GIT_COMMIT "unknown")
elseif(dirty)
  set(C3REG_GIT_COMMIT "${C3REG_GIT_COMMIT}-modified")
endif()
set(PROJECT_VERSION ${VERSION})
configure_file(${INPUT} ${OUTPUT} @ONLY)
