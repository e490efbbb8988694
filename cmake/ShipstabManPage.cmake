# cmake -DCLI=bin/shipstab -DHELP2MAN=... -DOUT=shipstab.1 -P ShipstabManPage.cmake
# The man page from the help itself: `shipstab --help`, `--version` and every verb's --help
# (an included VERBS section), by help2man.
execute_process(COMMAND ${CLI} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${CLI} --help failed")
endif()
string(REGEX MATCH "Subcommands:\n.*" list "${help}")
string(REGEX MATCHALL "\n  ([a-z-]+)" verbs "${list}")
set(include "[VERBS]\n")
foreach(line IN LISTS verbs)
  string(STRIP "${line}" verb)
  execute_process(COMMAND ${CLI} ${verb} --help OUTPUT_VARIABLE verb_help)
  string(REPLACE "\\" "\\\\" verb_help "${verb_help}")
  string(APPEND include ".SS ${verb}\n.nf\n${verb_help}.fi\n")
endforeach()
file(WRITE ${OUT}.include "${include}")
execute_process(COMMAND ${HELP2MAN} --no-info --no-discard-stderr
                        --name "linearization, stability and maneuvering of 3-DOF ship models"
                        --include ${OUT}.include --output ${OUT} ${CLI}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed")
endif()
