vf2_add_child_directories()
