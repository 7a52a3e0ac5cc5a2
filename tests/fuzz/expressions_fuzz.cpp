// libFuzzer target: any text as an expression over two defined names. Evaluation must
// return a number or throw std::runtime_error with the problem, never crash.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "scene_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  surge::scenes::detail::Expressions expressions;
  expressions.define("N", 10000.0);
  expressions.define("w", 2.5);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)expressions.evaluate(text);
    (void)expressions.uses(text, "N");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
