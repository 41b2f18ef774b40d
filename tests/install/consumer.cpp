// Reads a mesh, compares it with itself and with a noisy copy, as the
// README's Library section does; prints the two TPDM values.
#include <cstdio>

#include <tpdm/tpdm.hpp>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const tpdm::Mesh ref = tpdm::read_mesh(argv[1]);
  tpdm::NoiseOptions noise;
  noise.amplitude = 0.002;
  const tpdm::Mesh noisy = tpdm::add_noise(ref, noise);
  const tpdm::PreparedReference prepared(ref);
  std::printf("%s %.17g %.17g\n", std::string(tpdm::version()).c_str(), tpdm::compare(prepared, ref).tpdm,
              tpdm::compare(ref, noisy).tpdm);
  return 0;
}
