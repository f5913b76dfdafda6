# Build step of cmake/Sm7Layering.cmake: fails when a file includes a project header from a folder
# its target does not depend on. Arguments (-D): TARGET, ALLOWED and FILES (comma-separated), ROOT
# (the source tree), STAMP (touched on success).
string(REPLACE "," ";" allowed "${ALLOWED}")
string(REPLACE "," ";" files "${FILES}")
set(errors "")
foreach(file ${files})
  file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  foreach(line ${lines})
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*" "\\1" header "${line}")
    get_filename_component(folder ${header} DIRECTORY)
    # A header named without a folder is the file's neighbour (tests' support files).
    if(folder STREQUAL "")
      continue()
    endif()
    if(NOT EXISTS ${ROOT}/${header})
      continue()  # generated headers (the version) and system-style headers in quotes
    endif()
    list(FIND allowed ${folder} found)
    if(found EQUAL -1)
      file(RELATIVE_PATH rel ${ROOT} ${file})
      string(APPEND errors "  ${rel}: #include \"${header}\"\n")
    endif()
  endforeach()
endforeach()
if(errors)
  string(REPLACE ";" ", " allowed_text "${allowed}")
  message(FATAL_ERROR "${TARGET} includes from folders it does not depend on:\n${errors}"
                      "It may include only from: ${allowed_text}. Either the code belongs in "
                      "another folder, or the dependency is missing in CMake (and is it an arrow "
                      "that may exist? see docs/architecture.md).")
endif()
file(TOUCH ${STAMP})
