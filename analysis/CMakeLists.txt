add_library(dtraj_analysis statistics.cpp sequential.cpp paired.cpp drivers.cpp)
add_library(dtraj::analysis ALIAS dtraj_analysis)
target_link_libraries(dtraj_analysis PUBLIC dtraj::kernel PRIVATE dtraj_warnings)

dtraj_install_headers(analysis statistics.hpp sequential.hpp paired.hpp drivers.hpp)
