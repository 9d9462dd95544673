add_library(device_model INTERFACE)
