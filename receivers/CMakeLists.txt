# Receivers people already use: the VMC protocol (usolver::vmc, for usolver-vmc), the Python
# receiver (import usolver; build/python), the Blender add-on (receivers/blender) and the browser
# view (usolver-view's page, receivers/view). docs/receivers.md.
add_subdirectory(vmc)
add_subdirectory(python)
add_subdirectory(blender)
add_subdirectory(view)
