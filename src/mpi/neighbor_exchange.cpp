#include "mpi/neighbor_exchange.hpp"

namespace fedem {

void exchange_with_neighbors(MPI_Comm comm, int left, int right, NeighborBuffers &buf, bool sizes_known) {
  const int peer[2] = {left, right};
  constexpr int tag_size = 7101, tag_data = 7102;
  if (!sizes_known) {
    long long send_n[2] = {static_cast<long long>(buf.send[0].size()),
                           static_cast<long long>(buf.send[1].size())};
    long long recv_n[2] = {0, 0};
    MPI_Request req[4];
    for (int s = 0; s < 2; ++s) {
      // A message sent to the right arrives at the right neighbour's left side: tag by side.
      MPI_Irecv(&recv_n[s], 1, MPI_LONG_LONG, peer[s], tag_size + (1 - s), comm, &req[s]);
      MPI_Isend(&send_n[s], 1, MPI_LONG_LONG, peer[s], tag_size + s, comm, &req[2 + s]);
    }
    MPI_Waitall(4, req, MPI_STATUSES_IGNORE);
    for (int s = 0; s < 2; ++s) buf.recv[s].resize(peer[s] == MPI_PROC_NULL ? 0 : recv_n[s]);
  }
  MPI_Request req[4];
  for (int s = 0; s < 2; ++s) {
    MPI_Irecv(buf.recv[s].data(), static_cast<int>(buf.recv[s].size()), MPI_DOUBLE, peer[s],
              tag_data + (1 - s), comm, &req[s]);
    MPI_Isend(buf.send[s].data(), static_cast<int>(buf.send[s].size()), MPI_DOUBLE, peer[s], tag_data + s,
              comm, &req[2 + s]);
  }
  MPI_Waitall(4, req, MPI_STATUSES_IGNORE);
}

}  // namespace fedem
