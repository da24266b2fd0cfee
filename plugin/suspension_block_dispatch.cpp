// block_kernels(): the SIMD copy of the pair style's block kernel for simd::level().
#include "suspension_block.h"

namespace lbfs::suspension {

LBFS_SIMD_DECLARE_TABLES(BlockKernels, block_table)

const BlockKernels &block_kernels() { return *block_table_of(simd::level()); }

const BlockKernels *block_kernels(simd::Level level)
{
  return simd::available(level) ? block_table_of(level) : nullptr;
}

}    // namespace lbfs::suspension
