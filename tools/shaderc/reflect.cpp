#include "reflect.h"

#include <algorithm>

#include <glslang/SPIRV/spirv.hpp>

namespace relume::shaderc {
namespace {

constexpr uint32_t kNone = ~0u;

struct MemberLayout {
  uint32_t offset = 0;
  uint32_t matrix_stride = 0;
  bool row_major = false;
};

// Everything we learn about one result id; `op` points at its defining instruction.
struct IdInfo {
  const uint32_t* op = nullptr;
  uint32_t word_count = 0;
  std::string name;
  uint32_t set = kNone;
  uint32_t binding = kNone;
  uint32_t spec_id = kNone;
  uint32_t array_stride = 0;
  bool block = false;
  bool buffer_block = false;
  std::vector<MemberLayout> members;

  uint32_t opcode() const { return op ? (op[0] & 0xffff) : 0; }
};

std::string read_literal_string(const uint32_t* words, uint32_t word_count) {
  std::string s;
  for (uint32_t i = 0; i < word_count; ++i) {
    for (int byte = 0; byte < 4; ++byte) {
      char c = char((words[i] >> (byte * 8)) & 0xff);
      if (c == 0) return s;
      s += c;
    }
  }
  return s;
}

// Where the result id sits for the instructions reflection reads, and the fewest words each
// must have for the operands we index (result_word 0: not one we read).
struct DefiningOp {
  uint32_t result_word = 0;
  uint32_t min_words = 0;
};

DefiningOp defining_op(spv::Op op) {
  switch (op) {
    case spv::OpTypeBool:
    case spv::OpTypeSampler:
    case spv::OpTypeStruct:
    case spv::OpTypeAccelerationStructureKHR: return {1, 2};
    case spv::OpTypeInt:
    case spv::OpTypeFloat:
    case spv::OpTypeSampledImage:
    case spv::OpTypeRuntimeArray: return {1, 3};
    case spv::OpTypeVector:
    case spv::OpTypeMatrix:
    case spv::OpTypeArray:
    case spv::OpTypePointer: return {1, 4};
    case spv::OpTypeImage: return {1, 9};
    case spv::OpSpecConstantTrue:
    case spv::OpSpecConstantFalse: return {2, 3};
    case spv::OpConstant:
    case spv::OpSpecConstant:
    case spv::OpVariable: return {2, 4};
    default: return {};
  }
}

struct Module {
  std::vector<IdInfo> ids;

  const IdInfo* get(uint32_t id) const { return id < ids.size() && ids[id].op ? &ids[id] : nullptr; }

  // Value of an integer constant (array lengths); spec constants give their default value.
  uint32_t constant_value(uint32_t id) const {
    const IdInfo* info = get(id);
    if (!info || info->word_count < 4) return 1;
    spv::Op op = spv::Op(info->opcode());
    if (op == spv::OpConstant || op == spv::OpSpecConstant) return info->op[3];
    return 1;
  }

  uint32_t type_size(uint32_t type_id, const MemberLayout& layout) const {
    const IdInfo* t = get(type_id);
    if (!t) return 0;
    const uint32_t* op = t->op;
    switch (spv::Op(t->opcode())) {
      case spv::OpTypeBool: return 4;  // bools in blocks are stored as 32-bit values
      case spv::OpTypeInt:
      case spv::OpTypeFloat: return op[2] / 8;
      case spv::OpTypeVector: return op[3] * type_size(op[2], layout);
      case spv::OpTypeMatrix: {
        uint32_t columns = op[3];
        const IdInfo* column = get(op[2]);
        uint32_t rows = column && column->opcode() == spv::OpTypeVector ? column->op[3] : 1;
        if (layout.matrix_stride) return layout.matrix_stride * (layout.row_major ? rows : columns);
        return columns * type_size(op[2], layout);
      }
      case spv::OpTypeArray: {
        uint32_t length = constant_value(op[3]);
        if (t->array_stride) return length * t->array_stride;
        return length * type_size(op[2], layout);
      }
      case spv::OpTypeRuntimeArray: return 0;
      case spv::OpTypeStruct: {
        uint32_t size = 0;
        for (uint32_t m = 0; m + 2 < t->word_count; ++m) {
          MemberLayout member = m < t->members.size() ? t->members[m] : MemberLayout{};
          size = std::max(size, member.offset + type_size(op[2 + m], member));
        }
        return size;
      }
      default: return 0;
    }
  }

  VkDescriptorType descriptor_type(uint32_t storage_class, const IdInfo& type) const {
    switch (spv::StorageClass(storage_class)) {
      case spv::StorageClassUniform:
        if (type.buffer_block) return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
      case spv::StorageClassStorageBuffer: return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      case spv::StorageClassUniformConstant: break;
      default: return VK_DESCRIPTOR_TYPE_MAX_ENUM;
    }
    switch (spv::Op(type.opcode())) {
      case spv::OpTypeSampler: return VK_DESCRIPTOR_TYPE_SAMPLER;
      case spv::OpTypeSampledImage: return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
      case spv::OpTypeAccelerationStructureKHR: return VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
      case spv::OpTypeImage: {
        // OpTypeImage result, sampled type, dim, depth, arrayed, ms, sampled, format
        uint32_t dim = type.op[3];
        uint32_t sampled = type.op[7];
        if (dim == spv::DimSubpassData) return VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT;
        if (dim == spv::DimBuffer)
          return sampled == 2 ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
        return sampled == 2 ? VK_DESCRIPTOR_TYPE_STORAGE_IMAGE : VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
      }
      default: return VK_DESCRIPTOR_TYPE_MAX_ENUM;
    }
  }
};

}  // namespace

bool reflect_spirv(std::span<const uint32_t> words, Reflection& out, std::string& error) {
  out = {};
  if (words.size() < 5 || words[0] != spv::MagicNumber) {
    error = "not a SPIR-V module";
    return false;
  }
  uint32_t bound = words[3];
  if (bound > (1u << 22)) {
    error = "SPIR-V id bound is implausibly large";
    return false;
  }

  Module module;
  module.ids.resize(bound);
  auto id_at = [&](uint32_t id) -> IdInfo* { return id < bound ? &module.ids[id] : nullptr; };

  struct Variable {
    uint32_t id, pointer_type, storage_class;
  };
  std::vector<Variable> variables;

  for (size_t i = 5; i < words.size();) {
    const uint32_t* op = &words[i];
    uint32_t word_count = op[0] >> 16;
    if (word_count == 0 || i + word_count > words.size()) {
      error = "truncated SPIR-V instruction";
      return false;
    }
    i += word_count;

    spv::Op opcode = spv::Op(op[0] & 0xffff);
    DefiningOp def = defining_op(opcode);
    if (def.result_word && word_count >= def.min_words) {
      if (IdInfo* info = id_at(op[def.result_word])) {
        info->op = op;
        info->word_count = word_count;
      }
    }

    switch (opcode) {
      case spv::OpName:
        if (word_count >= 3)
          if (IdInfo* info = id_at(op[1])) info->name = read_literal_string(op + 2, word_count - 2);
        break;
      case spv::OpDecorate: {
        IdInfo* info = word_count >= 3 ? id_at(op[1]) : nullptr;
        if (!info) break;
        uint32_t literal = word_count >= 4 ? op[3] : 0;
        switch (spv::Decoration(op[2])) {
          case spv::DecorationDescriptorSet: info->set = literal; break;
          case spv::DecorationBinding: info->binding = literal; break;
          case spv::DecorationSpecId: info->spec_id = literal; break;
          case spv::DecorationArrayStride: info->array_stride = literal; break;
          case spv::DecorationBlock: info->block = true; break;
          case spv::DecorationBufferBlock: info->buffer_block = true; break;
          default: break;
        }
        break;
      }
      case spv::OpMemberDecorate: {
        IdInfo* info = word_count >= 4 ? id_at(op[1]) : nullptr;
        if (!info || op[2] > 4096) break;
        if (info->members.size() <= op[2]) info->members.resize(op[2] + 1);
        MemberLayout& member = info->members[op[2]];
        uint32_t literal = word_count >= 5 ? op[4] : 0;
        switch (spv::Decoration(op[3])) {
          case spv::DecorationOffset: member.offset = literal; break;
          case spv::DecorationMatrixStride: member.matrix_stride = literal; break;
          case spv::DecorationRowMajor: member.row_major = true; break;
          case spv::DecorationColMajor: member.row_major = false; break;
          default: break;
        }
        break;
      }
      case spv::OpVariable:
        if (word_count >= 4) variables.push_back({op[2], op[1], op[3]});
        break;
      default: break;
    }
  }

  for (const Variable& var : variables) {
    const IdInfo* pointer = module.get(var.pointer_type);
    if (!pointer || pointer->opcode() != spv::OpTypePointer) continue;
    const IdInfo* type = module.get(pointer->op[3]);
    if (!type) continue;

    if (var.storage_class == spv::StorageClassPushConstant) {
      out.push_constant_size = std::max(out.push_constant_size, module.type_size(pointer->op[3], {}));
      continue;
    }

    // Arrays of descriptors: multiply the sizes out, an unsized array means "runtime sized" (0).
    uint32_t count = 1;
    while (type && (type->opcode() == spv::OpTypeArray || type->opcode() == spv::OpTypeRuntimeArray)) {
      count = type->opcode() == spv::OpTypeArray ? count * module.constant_value(type->op[3]) : 0;
      type = module.get(type->op[2]);
    }
    if (!type) continue;
    VkDescriptorType descriptor = module.descriptor_type(var.storage_class, *type);
    if (descriptor == VK_DESCRIPTOR_TYPE_MAX_ENUM) continue;

    const IdInfo* info = module.get(var.id);
    if (!info) continue;
    Binding b;
    b.set = info->set == kNone ? 0 : info->set;
    b.binding = info->binding == kNone ? 0 : info->binding;
    b.type = descriptor;
    b.count = count;
    b.name = info->name.empty() ? type->name : info->name;
    out.bindings.push_back(std::move(b));
  }
  std::sort(out.bindings.begin(), out.bindings.end(),
            [](const Binding& a, const Binding& b) { return a.set != b.set ? a.set < b.set : a.binding < b.binding; });

  for (const IdInfo& info : module.ids) {
    spv::Op op = spv::Op(info.opcode());
    bool scalar_spec = op == spv::OpSpecConstant || op == spv::OpSpecConstantTrue || op == spv::OpSpecConstantFalse;
    if (scalar_spec && info.spec_id != kNone) out.spec_constants.push_back({info.spec_id, info.name});
  }
  std::sort(out.spec_constants.begin(), out.spec_constants.end(),
            [](const SpecConstant& a, const SpecConstant& b) { return a.id < b.id; });
  return true;
}

const char* descriptor_type_name(VkDescriptorType type) {
  switch (type) {
    case VK_DESCRIPTOR_TYPE_SAMPLER: return "VK_DESCRIPTOR_TYPE_SAMPLER";
    case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: return "VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER";
    case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE: return "VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE";
    case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: return "VK_DESCRIPTOR_TYPE_STORAGE_IMAGE";
    case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: return "VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER";
    case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER: return "VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER";
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: return "VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER";
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return "VK_DESCRIPTOR_TYPE_STORAGE_BUFFER";
    case VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT: return "VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT";
    case VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR: return "VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR";
    default: return "VK_DESCRIPTOR_TYPE_MAX_ENUM";
  }
}

}  // namespace relume::shaderc
