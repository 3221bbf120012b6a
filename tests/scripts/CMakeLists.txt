# Script tests of scripts/ and of what the binary does with them (not Catch2):
#   scripts/install_layout  cmake --install into a temporary prefix; the installed binary, run in
#                           an empty folder with a scrubbed environment, draws the figures of one
#                           sweep of every kind and writes their index.html; the installed Python
#                           package imports and runs (install_test.sh)
#   scripts/results_folder  links planted in a results folder are not written through, figures/
#                           holds only what the last run drew (results_folder_test.py)
#   scripts/page_chromium   a sweep's index.html opened in headless Chromium (page_test.py); skipped
#                           (exit 77) without chromium unless CI is set, where it fails
#   scripts/plot_intervals  what the figures' footnotes say about their error bars: Wilson for
#                           crude P, normal for importance-sampled P (plot_intervals_test.py)
add_test(NAME scripts/install_layout
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
add_test(NAME scripts/page_chromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/page_test.py $<TARGET_FILE:platoon>)
add_test(NAME scripts/results_folder
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/results_folder_test.py $<TARGET_FILE:platoon>)
add_test(NAME scripts/plot_intervals
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_intervals_test.py)
set_tests_properties(scripts/plot_intervals PROPERTIES SKIP_RETURN_CODE 77)
set_tests_properties(scripts/install_layout scripts/page_chromium scripts/results_folder
                     PROPERTIES TIMEOUT 600)
set_tests_properties(scripts/page_chromium PROPERTIES SKIP_RETURN_CODE 77 LABELS pages)
