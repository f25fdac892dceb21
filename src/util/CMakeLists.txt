target_sources(hibmpm PRIVATE atomic_file.cpp json.cpp progress.cpp checksum.cpp signals.cpp expression.cpp collective.cpp)
