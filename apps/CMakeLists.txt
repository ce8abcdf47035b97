add_subdirectory(bmds)
