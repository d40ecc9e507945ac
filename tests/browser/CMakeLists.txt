# The dashboard (server/dashboard.html, served by grainstormd at GET /) in headless Chromium
# (Debian's `chromium`), driven over the DevTools pipe by a standard-library Python script: a real
# daemon, a job streaming frames, the page's DOM checked as it updates. Label `browser`; the
# screenshot it takes is left in this directory's build folder as dashboard.png.
if(TARGET grainstormd)
  add_test(NAME browser.dashboard
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_test.py
                   --daemon $<TARGET_FILE:grainstormd> --artifacts ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(browser.dashboard PROPERTIES LABELS browser TIMEOUT 300)
endif()
