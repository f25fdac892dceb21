target_sources(hibmpm PRIVATE setup.cpp simulation.cpp)
