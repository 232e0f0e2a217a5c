#include <cstdio>

#include "relume_shaders/all.h"

int main() {
  for (const relume::shaders::ShaderBlob* blob : relume::shaders::all_shaders())
    std::printf("%s %zu words\n", blob->name, blob->code_word_count);
  std::printf("%zu shaders\n", relume::shaders::all_shaders().size());
  return relume::shaders::a_frag.push_constant_size == relume::shaders::a_frag_push_constant_size ? 0 : 1;
}
