#include "mpi/all_to_all.hpp"

namespace fedem {

std::vector<double> exchange_all(MPI_Comm comm, const std::vector<double> &send,
                                 const std::vector<int> &counts) {
  const int n = static_cast<int>(counts.size());
  std::vector<int> rcount(n), sdisp(n), rdisp(n);
  MPI_Alltoall(counts.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, comm);
  int stotal = 0, rtotal = 0;
  for (int k = 0; k < n; ++k) {
    sdisp[k] = stotal;
    stotal += counts[k];
    rdisp[k] = rtotal;
    rtotal += rcount[k];
  }
  std::vector<double> recv(static_cast<std::size_t>(rtotal));
  MPI_Alltoallv(send.data(), counts.data(), sdisp.data(), MPI_DOUBLE, recv.data(), rcount.data(),
                rdisp.data(), MPI_DOUBLE, comm);
  return recv;
}

}  // namespace fedem
