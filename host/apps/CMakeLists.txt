# Stand-alone node programs, one folder each.
d6_add_subdirectories()
