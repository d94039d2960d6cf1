// app/held_state.hpp at np = 1, 2, 3: a coupled run (grains falling onto a clamped geogrid strip,
// an FE step every 10 DE steps) whose state is held in the middle of an FE interval, run on and then
// put back, goes on bit for bit as it did from that state (the particles and the interval's nodal
// sums), with the run's clock going on; the same through a checkpoint file's group.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cstdio>

#include "../coupling/heap_on_strip.hpp"
#include "app/held_state.hpp"
#include "dem/particle_io.hpp"
#include "io/checkpoint.hpp"

namespace fedem {

TEST(HeldState, ACoupledRunGoesOnBitwiseFromTheStateItWentBackTo) {
  const MPI_Comm world = PETSC_COMM_WORLD;
  Coupled c(world, 2, 10);
  for (int k = 0; k < 1203; ++k) c.step();  // landed, in contact; 3 steps into an FE interval
  ASSERT_EQ(c.coupling->steps_in_interval(), 3);
  HeldState held;
  held.capture(*c.dem, c.model.get(), c.dr.get(), c.coupling.get());
  EXPECT_EQ(held.step(), 1203);
  const std::string path = "held_state_test_np" + std::to_string([&] {
                             int n = 1;
                             MPI_Comm_size(world, &n);
                             return n;
                           }()) +
                           ".h5";
  {
    CheckpointWriter w(world, path, c.dem->step_count(), c.dem->time());
    held.write(w, "held");
    w.commit();
  }
  for (int k = 0; k < 500; ++k) c.step();
  const Result expected = gather(c);
  const std::int64_t facet_contacts = c.coupling->contact_count();
  EXPECT_GT(facet_contacts, 10) << "the grains must rest on the strip's facets";

  // Back to the held state (the clock goes on), the same 500 steps again.
  const std::int64_t now = c.dem->step_count();
  const double t_now = c.dem->time();
  held.restore(*c.dem, c.model.get(), c.dr.get(), c.coupling.get());
  EXPECT_EQ(c.dem->step_count(), now);
  EXPECT_EQ(c.dem->time(), t_now);
  EXPECT_EQ(c.coupling->steps_in_interval(), 3);
  for (int k = 0; k < 500; ++k) c.step();
  {
    SCOPED_TRACE("restored from memory");
    const Result got = gather(c);  // collective
    if (rank_of(world) == 0) expect_identical(expected, got);
  }

  // The held state read back from the checkpoint's group.
  HeldState read;
  {
    CheckpointReader r(world, path);
    read.read(r, "held", c.model.get());
  }
  EXPECT_EQ(read.step(), 1203);
  read.restore(*c.dem, c.model.get(), c.dr.get(), c.coupling.get());
  for (int k = 0; k < 500; ++k) c.step();
  {
    SCOPED_TRACE("restored from the file");
    const Result got = gather(c);  // collective
    if (rank_of(world) == 0) expect_identical(expected, got);
  }
  if (rank_of(world) == 0) {
    std::printf("held at step 1203, 500 steps on from it three times: the same bits (%lld facet contacts)\n",
                static_cast<long long>(facet_contacts));
    std::remove(path.c_str());
  }
}

}  // namespace fedem
