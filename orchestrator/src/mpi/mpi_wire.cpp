#include "mpi_wire.hpp"

#include <mpi.h>

#include <limits>
#include <stdexcept>
#include <string>

namespace sweep::orchestrator::mpi_wire {

void send(int rank, Tag tag, const nlohmann::json& body) {
  const std::vector<std::uint8_t> data = nlohmann::json::to_cbor(body);
  if (data.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI message of " + std::to_string(data.size()) +
                             " bytes is larger than MPI's int count allows");
  MPI_Send(data.data(), static_cast<int>(data.size()), MPI_BYTE, rank, static_cast<int>(tag),
           MPI_COMM_WORLD);
}

std::optional<Message> poll(int source) {
  int waiting = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
  if (!waiting) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  std::vector<std::uint8_t> data(static_cast<std::size_t>(count));
  MPI_Recv(data.data(), count, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  Message message;
  message.source = status.MPI_SOURCE;
  message.tag = static_cast<Tag>(status.MPI_TAG);
  message.body = nlohmann::json::from_cbor(data);
  return message;
}

nlohmann::json bytes(const std::vector<std::uint8_t>& data) {
  return nlohmann::json::binary(data);
}

std::vector<std::uint8_t> bytes_of(const nlohmann::json& value) {
  return value.get_binary();
}

nlohmann::json impulse_message(const engine::ImpulseSpec& spec) {
  return {{"mode", engine::impulse_mode_name(spec.mode)},
          {"fraction", spec.fraction},
          {"u", spec.u},
          {"r0_over_R", spec.r0_over_R},
          {"x0_over_R", spec.x0_over_R},
          {"y0_over_R", spec.y0_over_R},
          {"sense", spec.sense},
          {"seed", spec.seed}};
}

engine::ImpulseSpec impulse_from_message(const nlohmann::json& message) {
  engine::ImpulseSpec spec;
  spec.mode = engine::impulse_mode_from_name(message.at("mode").get<std::string>());
  spec.fraction = message.at("fraction").get<double>();
  spec.u = message.at("u").get<double>();
  spec.r0_over_R = message.at("r0_over_R").get<double>();
  spec.x0_over_R = message.at("x0_over_R").get<double>();
  spec.y0_over_R = message.at("y0_over_R").get<double>();
  spec.sense = message.at("sense").get<int>();
  spec.seed = message.at("seed").get<std::uint64_t>();
  return spec;
}

}  // namespace sweep::orchestrator::mpi_wire
