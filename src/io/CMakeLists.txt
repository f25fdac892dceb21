target_sources(hibmpm PRIVATE case_schema.cpp case_file.cpp case_config.cpp checkpoint.cpp vtk.cpp csv.cpp)
