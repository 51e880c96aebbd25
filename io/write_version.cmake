# Writes io/version.h with the git revision of the source tree at build time (run by the
# demcal_revision target before every build), so a binary never records a stale revision.
# configure_file leaves the header untouched when nothing changed, so nothing recompiles.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE DEMCAL_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE DEMCAL_GIT_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DEMCAL_GIT_REVISION)
  set(DEMCAL_GIT_REVISION "unknown")
elseif(DEMCAL_GIT_DIRTY)
  set(DEMCAL_GIT_REVISION "${DEMCAL_GIT_REVISION}-dirty")
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
