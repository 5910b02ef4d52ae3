# The streaming mode (docs/streaming.md): the causal filter, scorer and
# engine in core (and the messages of the decoder they share with the
# offline segmentation), and contactid-estimate --stream end to end.
contactid_test(NAME test_stream
  SOURCES forward_filter_test.cpp causal_scorer_test.cpp stream_engine_test.cpp
    decoder_messages_test.cpp fast_path_test.cpp stream_c4_test.cpp
  LIBRARIES contactid_core contactid_registry contactid_pegsim)
contactid_test(NAME test_stream_cli SOURCES stream_cli_test.cpp
  LIBRARIES contactid_core contactid_pegsim nlohmann_json::nlohmann_json)
add_dependencies(test_stream_cli contactid_estimate)
target_compile_definitions(test_stream_cli PRIVATE
  CONTACTID_ESTIMATE_EXE="$<TARGET_FILE:contactid_estimate>")
