// Every view of assets/golden/manifest.txt rendered from the committed input
// and compared with its golden PNG (exact on llvmpipe, or within the stated
// tolerance of image_util.h). On a mismatch the picture and an amplified
// difference are left in <build>/tests/images/out/ for a look.
#include <gtest/gtest.h>

#include "fixture.h"

namespace ratchet::test {
namespace {

TEST(Golden, ManifestListsEveryView) {
  const auto m = golden_manifest();
  std::vector<std::string> views;
  for (const auto& e : m) views.push_back(e.view);
  for (const char* v : {"disks", "contacts", "vortex", "loop", "dashboard"})
    EXPECT_NE(std::find(views.begin(), views.end(), v), views.end()) << v << " has no golden";
}

TEST(Golden, EveryViewMatches) {
  const ViewData& d = golden_input();
  ASSERT_FALSE(d.snapshot.x.empty());
  for (const auto& e : golden_manifest()) {
    SCOPED_TRACE(e.view);
    SnapshotView view;
    ASSERT_TRUE(parse_view(e.view, view));
    const Image got = to_image(render_offscreen(d, view, e.w, e.h));
    const std::string golden_path = golden_dir() + "/" + e.view + ".png";
    const Image want = read_png(golden_path);
    ASSERT_GT(want.w, 0) << "cannot read " << golden_path << " (scripts/regen_goldens.sh writes it)";
    const Diff diff = compare(got, want, kThreshold);
    if (!within_tolerance(diff)) {
      const std::string base = out_dir() + "/" + e.view;
      write_png(base + ".actual.png", got.w, got.h, got.rgb);
      const Image di = diff_image(got, want);
      if (di.w) write_png(base + ".diff.png", di.w, di.h, di.rgb);
      ADD_FAILURE() << e.view << " differs from " << golden_path << ": size match " << diff.same_size
                    << ", max " << diff.max << ", mean " << diff.mean << ", " << diff.over << " pixels off by > "
                    << kThreshold << " (" << 100 * diff.over_fraction << " %). Picture: " << base
                    << ".actual.png, difference x8: " << base
                    << ".diff.png. If the change is intended: scripts/regen_goldens.sh";
    } else if (!diff.exact()) {
      std::printf("note: %s is within tolerance but not exact (max %d, mean %.3g)\n", e.view.c_str(), diff.max,
                  diff.mean);
    }
  }
}

TEST(Golden, RenderingIsDeterministic) {
  const ViewData& d = golden_input();
  const Image a = to_image(render_offscreen(d, SnapshotView::dashboard, 640, 400));
  const Image b = to_image(render_offscreen(d, SnapshotView::dashboard, 640, 400));
  EXPECT_TRUE(compare(a, b, 0).exact());
}

}  // namespace
}  // namespace ratchet::test
