#pragma once

#include <string>

namespace pushlab {

// Prints a bag's topics, types, counts, rates and time range; 0 on success.
int print_bag_info(const std::string& path);

}  // namespace pushlab
