# Tests of the host runtime's processes, one folder per component.
d6_add_subdirectories()
