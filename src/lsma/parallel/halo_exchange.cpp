#include "lsma/parallel/halo_exchange.hpp"

#include <string>
#include <utility>

#include "lsma/core/error.hpp"

namespace lsma {

namespace {
constexpr int halo_tag = 17;

void check(int status, const char* what) {
  LSMA_REQUIRE(status == MPI_SUCCESS, std::string("halo exchange: ") + what +
                                          " failed (MPI error " + std::to_string(status) + ")");
}
}  // namespace

HaloExchange::HaloExchange(MPI_Comm comm, HaloPattern pattern) : pattern_(std::move(pattern)) {
  check(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
  send_buffers_.resize(pattern_.links.size());
  recv_buffers_.resize(pattern_.links.size());
  requests_.assign(2 * pattern_.links.size(), MPI_REQUEST_NULL);
}

HaloExchange::~HaloExchange() {
  // An exchange left under way (an exception between start and finish) is completed, so that
  // no buffer is freed under a pending request.
  if (in_flight_)
    MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized && comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

void HaloExchange::start(std::span<double* const> arrays) {
  LSMA_REQUIRE(!in_flight_, "halo exchange: start() while an exchange is under way");
  arrays_.assign(arrays.begin(), arrays.end());
  const std::size_t na = arrays_.size();
  const std::size_t links = pattern_.links.size();
  // Receives first, so that a message arriving early finds its buffer posted.
  for (std::size_t l = 0; l < links; ++l) {
    const auto& link = pattern_.links[l];
    recv_buffers_[l].resize(na * link.recv.size());
    check(MPI_Irecv(recv_buffers_[l].data(), static_cast<int>(recv_buffers_[l].size()), MPI_DOUBLE,
                    link.rank, halo_tag, comm_, &requests_[l]),
          "MPI_Irecv");
  }
  for (std::size_t l = 0; l < links; ++l) {
    const auto& link = pattern_.links[l];
    auto& buf = send_buffers_[l];
    buf.resize(na * link.send.size());
    double* out = buf.data();
    for (double* a : arrays_)
      for (int i : link.send) *out++ = a[i];
    check(MPI_Isend(buf.data(), static_cast<int>(buf.size()), MPI_DOUBLE, link.rank, halo_tag,
                    comm_, &requests_[links + l]),
          "MPI_Isend");
  }
  in_flight_ = true;
}

void HaloExchange::finish() {
  LSMA_REQUIRE(in_flight_, "halo exchange: finish() without start()");
  in_flight_ = false;
  check(MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE),
        "MPI_Waitall");
  for (std::size_t l = 0; l < pattern_.links.size(); ++l) {
    const auto& link = pattern_.links[l];
    const double* in = recv_buffers_[l].data();
    for (double* a : arrays_)
      for (int i : link.recv) a[i] = *in++;
  }
}

}  // namespace lsma
