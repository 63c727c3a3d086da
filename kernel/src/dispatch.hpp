// Internal: the kernel table of an ISA and the CPU's support for it (dispatch.cpp).
#pragma once

#include "kernel_table.hpp"

namespace spanshade::detail {
const KernelTable* table_for(Isa isa) noexcept;  // nullptr if the ISA is not compiled in
bool cpu_supports(Isa isa) noexcept;             // CPU and OS (XCR0) support
}  // namespace spanshade::detail
