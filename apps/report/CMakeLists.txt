# contactid-report is a Python program (Debian's python3-matplotlib draws the
# figures), so there is nothing to compile: the launcher goes to bin/ and its
# package to share/contactid/report/contactid_report/, in the build tree and in an install
# alike, which is where the launcher looks for it. contactid-estimate --report
# runs the contactid-report found beside itself.
set(CONTACTID_REPORT_MODULES
  __init__.py cli.py errors.py inputs.py csv_out.py style.py bands.py
  segmentation_figure.py acceptance_figure.py estimates_figure.py hole_figure.py
  index_page.py)
set(CONTACTID_REPORT_SHARE share/contactid/report/contactid_report)

# configure_file re-copies whenever a source changes (CMake re-runs itself).
configure_file(contactid_report.py ${PROJECT_BINARY_DIR}/bin/contactid-report COPYONLY
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
  WORLD_READ WORLD_EXECUTE)
foreach(module ${CONTACTID_REPORT_MODULES})
  configure_file(contactid_report/${module}
    ${PROJECT_BINARY_DIR}/${CONTACTID_REPORT_SHARE}/${module} COPYONLY)
  list(APPEND CONTACTID_REPORT_SOURCES contactid_report/${module})
endforeach()

install(PROGRAMS contactid_report.py DESTINATION bin RENAME contactid-report)
install(FILES ${CONTACTID_REPORT_SOURCES} DESTINATION ${CONTACTID_REPORT_SHARE})
