#include "protocol/view_assembler.h"

#include <gtest/gtest.h>

namespace wildfire {
namespace {

GridSpec Grid() {
  FieldConfig f;
  f.size_x_m = f.size_y_m = 128;  // 2 x 2 tiles of 64 cells
  return GridSpec::FromConfig(f);
}

TileMsg Tile(int id, int revision, float value, int batch_tiles, int prev_batch, int epoch = 0) {
  TileMsg t;
  t.tile_id = id;
  t.revision = revision;
  t.epoch = epoch;
  t.batch_tiles = batch_tiles;
  t.prev_batch = prev_batch;
  t.samples.assign(64 * 64, value);
  return t;
}

FrameRef Frame(int revision, int in_revision, int in_epoch, int epoch = 0, double scale = 1.0) {
  FrameRef f;
  f.revision = revision;
  f.epoch = epoch;
  f.decay_scale = scale;
  f.tiles_in_revision = in_revision;
  f.tiles_in_epoch = in_epoch;
  return f;
}

TEST(ViewAssemblerTest, AFrameIsReadyOnlyWithAllItsTilesAndLaterTilesWait) {
  ViewAssembler v(Grid());
  v.Offer(Tile(0, 0, 1.0f, 2, -1));
  EXPECT_FALSE(v.Prepare(Frame(0, 2, 2)));
  EXPECT_NE(v.Missing(Frame(0, 2, 2)).find("holds 1/2 tiles"), std::string::npos)
      << v.Missing(Frame(0, 2, 2));
  v.Offer(Tile(3, 0, 2.0f, 2, -1));
  v.Offer(Tile(0, 10, 5.0f, 1, 0));  // the next frame's tile, ahead of its tick
  ASSERT_TRUE(v.Prepare(Frame(0, 2, 2, 0, 0.5)));
  EXPECT_EQ(v.view().Intensity(0, 0), 0.5) << "frame 0's version, scaled";
  EXPECT_EQ(v.view().Intensity(127, 127), 1.0);
  ASSERT_TRUE(v.Prepare(Frame(10, 1, 2)));
  EXPECT_EQ(v.view().Intensity(0, 0), 5.0);
  EXPECT_FALSE(v.Prepare(Frame(0, 2, 2))) << "an older frame is gone";
}

TEST(ViewAssemblerTest, AFrozenViewIsReadOnly) {
  ViewAssembler v(Grid());
  v.Offer(Tile(0, 0, 1.0f, 2, -1));
  v.Offer(Tile(3, 0, 2.0f, 2, -1));
  v.Offer(Tile(0, 10, 5.0f, 1, 0));
  ASSERT_TRUE(v.Prepare(Frame(0, 2, 2)));
  v.Freeze(true);
  EXPECT_TRUE(v.Prepare(Frame(0, 2, 2))) << "the prepared frame, read only";
  EXPECT_FALSE(v.Prepare(Frame(10, 1, 2))) << "a frozen view applies no tile";
  EXPECT_FALSE(v.PrepareIfComplete(Frame(10, 1, 2)));
  EXPECT_EQ(v.view().Intensity(0, 0), 1.0) << "still frame 0";
  EXPECT_THROW(v.Offer(Tile(1, 10, 3.0f, 1, 0)), std::logic_error);
  v.Freeze(false);
  EXPECT_TRUE(v.Prepare(Frame(10, 1, 2)));
  EXPECT_EQ(v.view().Intensity(0, 0), 5.0);
}

TEST(ViewAssemblerTest, ALostTileRepairedLaterCompletesTheFrame) {
  ViewAssembler v(Grid());
  v.Offer(Tile(0, 0, 1.0f, 2, -1));
  // tile 1 of frame 0 is lost; frame 5 changes tile 0 only and its tile arrives first
  v.Offer(Tile(0, 5, 3.0f, 1, 0));
  EXPECT_FALSE(v.Prepare(Frame(0, 2, 2)));
  v.Offer(Tile(1, 0, 2.0f, 2, -1));  // the repair
  v.Offer(Tile(1, 0, 9.0f, 2, -1));  // and a replay of it: ignored
  ASSERT_TRUE(v.Prepare(Frame(0, 2, 2)));
  EXPECT_EQ(v.view().Intensity(64, 0), 2.0);
  ASSERT_TRUE(v.Prepare(Frame(5, 1, 2)));
  EXPECT_EQ(v.view().Intensity(0, 0), 3.0);
  EXPECT_EQ(v.view().Intensity(64, 0), 2.0);
}

TEST(ViewAssemblerTest, AnEpochChangeReplacesTheSupport) {
  ViewAssembler v(Grid());
  v.Offer(Tile(0, 0, 1.0f, 2, -1));
  v.Offer(Tile(1, 0, 1.0f, 2, -1));
  ASSERT_TRUE(v.Prepare(Frame(0, 2, 2)));
  // A rebase at revision 20 republishes tile 0 only in epoch 1 (tile 1 has gone cold).
  v.Offer(Tile(0, 20, 4.0f, 1, 0, 1));
  EXPECT_FALSE(v.Prepare(Frame(20, 1, 2, 1))) << "epoch 1 has one tile, not two";
  ASSERT_TRUE(v.Prepare(Frame(20, 1, 1, 1, 0.25)));
  EXPECT_EQ(v.view().Intensity(0, 0), 1.0);
  EXPECT_EQ(v.view().epoch(), 1);
}

TEST(ViewAssemblerTest, TheBatchChainCountsOnlyUnbrokenBatches) {
  ViewAssembler v(Grid());
  EXPECT_EQ(v.HeldBatch(), -1);
  v.Offer(Tile(0, 0, 1, 2, -1));
  EXPECT_EQ(v.HeldBatch(), -1) << "half of batch 0";
  v.Offer(Tile(1, 0, 1, 2, -1));
  EXPECT_EQ(v.HeldBatch(), 0);
  v.Offer(Tile(2, 20, 1, 1, 10));  // batch 20 follows batch 10, which has not arrived
  EXPECT_EQ(v.HeldBatch(), 0);
  v.Offer(Tile(1, 10, 1, 1, 0));
  EXPECT_EQ(v.HeldBatch(), 20) << "10 completes the chain through 20";
  // A receiver that starts late (its first tile is not of the first batch) vouches for nothing.
  ViewAssembler late(Grid());
  late.Offer(Tile(0, 30, 1, 1, 20));
  EXPECT_EQ(late.HeldBatch(), -1);
}

}  // namespace
}  // namespace wildfire
