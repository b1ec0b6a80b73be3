// The AVX2 kernel of Texture::SampleAtLodInterleaved (texture.h), declared in a header with no
// inline code so that the file built for AVX2 (texture_avx2.cc) can include it.
#ifndef UAVRECON_SIM_WORLD_TEXTURE_KERNELS_H_
#define UAVRECON_SIM_WORLD_TEXTURE_KERNELS_H_

namespace uavrecon::world::internal {

// One mip level as Texture keeps it: `height` rows of `stride` = width + 1 texels (the last
// repeats the row's first), `width` and `height` powers of two.
struct TextureLevelView {
  const float* texels;
  int width, height, stride;
  float texels_per_m;
};

// Texture::SampleAtLodInterleaved's samples from `begin` on (interleaved quadruples u_m, v_m,
// lod, unused), eight at a time in AVX2's lanes, as long as the next eight's finer levels are
// one level or two adjacent ones (where a row's level of detail crosses an integer): the
// arithmetic of Texture's four-wide path lane for lane, so the same bits. Writes
// albedo[begin, i) and returns i, the first sample not done (fewer than eight are left, or the
// eight from i on span more than two levels). `levels` holds the texture's `level_count`
// levels, finest first. Requires base::CpuHasAvx2(); returns `begin` and does nothing when
// the build cannot make AVX2 code.
int SampleAtLodInterleavedAvx2(const TextureLevelView* levels, int level_count, const float* samples, int begin,
                               int count, float* albedo);

}  // namespace uavrecon::world::internal

#endif  // UAVRECON_SIM_WORLD_TEXTURE_KERNELS_H_
