// The generators that turn a record's field list (EBUG_RECORD_<Name>(F, A), see message_defs.h)
// into a struct, its ops (field_layout.h), its constexpr schema hash and a visitor for host tools.
// Every record of messages.h and stock_firmware.h goes through these; encoding and decoding is the
// one layout interpreter, so no record has code of its own.
//
// A family header (messages.h, stock_firmware.h) expands, in this order: FORWARD, the index enum
// (EBUG_GEN_INDEX, then an end marker and the op count), DECLARE_SCHEMA, RECORD_API (naming the
// family table), STRUCT, SCHEMA, OPS, VISIT; its .cpp defines the family table with FAMILY_PART.
#ifndef EBUG_PROTOCOL_RECORD_GEN_H
#define EBUG_PROTOCOL_RECORD_GEN_H

#include <stddef.h>
#include <stdint.h>

#include "ebug/protocol/byte_io.h"
#include "ebug/protocol/error.h"
#include "ebug/protocol/field_layout.h"
#include "ebug/protocol/schema_hash.h"

namespace ebug {
namespace protocol {

struct SchemaTag {};  // brings record_schema / record_index into argument-dependent lookup for core types

// An array's count is a u8, or a u16le when the capacity does not fit a byte: in the struct as on
// the wire.
constexpr bool array_count_wide(uint32_t capacity) {
  return capacity > 255;
}

template <bool kWide>
struct CountType {
  typedef uint8_t Type;
};
template <>
struct CountType<true> {
  typedef uint16_t Type;
};

// A record inside a record, as one field.
template <class Record>
struct Nested {
  typedef Record Value;
  static constexpr const char* tag() { return "record"; }
  static constexpr uint32_t schema_word() {
    return record_schema(SchemaTag(), kSchemaSeed, static_cast<const Record*>(nullptr));
  }
  static constexpr FieldOp op(uint16_t offset) {
    return field_op(FieldKind::kNested, offset, 0, 0,
                    record_index(SchemaTag(), static_cast<const Record*>(nullptr)));
  }
};

// The count of an array, range-checked against its capacity (see field_layout.h).
constexpr FieldOp array_count_op(uint16_t offset, uint32_t capacity) {
  return array_count_wide(capacity)
             ? field_op(FieldKind::kU16, offset, static_cast<uint8_t>(capacity & 0xFF),
                        static_cast<uint8_t>(capacity >> 8))
             : field_op(FieldKind::kU8, offset, 0, static_cast<uint8_t>(capacity + 1), 0);
}

// Ends a family table: an empty record (see EBUG_GEN_FAMILY_PART).
constexpr OpArray<1> kFamilyEnd = {{field_op(FieldKind::kRecord, 0, 0)}};

}  // namespace protocol
}  // namespace ebug

// --- generators (use inside namespace ebug::protocol) ----------------------------------------------
#define EBUG_GEN_FORWARD(Name) struct Name;

// The number of ops of a record: its header, one per field, two per array (count and items).
#define EBUG_GEN_OPS_FIELD(codec, member) +1
#define EBUG_GEN_OPS_ARRAY(Record, count, items, capacity) +2
#define EBUG_GEN_OP_COUNT(Name) (1 EBUG_RECORD_##Name(EBUG_GEN_OPS_FIELD, EBUG_GEN_OPS_ARRAY))

// Enumerators of a family's index enum: each record's first op follows the previous record's last.
#define EBUG_GEN_INDEX(Name) kOpsOf##Name, kOpsOf##Name##Last = kOpsOf##Name + EBUG_GEN_OP_COUNT(Name) - 1,

#define EBUG_GEN_DECLARE_SCHEMA(Name) constexpr uint32_t record_schema(SchemaTag, uint32_t hash, const Name*);

// `family` is the family table (a const FieldOp*); the record is at its index in it.
#define EBUG_GEN_RECORD_API(Name, family)                   \
  constexpr uint8_t record_index(SchemaTag, const Name*) {  \
    return kOpsOf##Name;                                    \
  }                                                         \
  inline void record_write(ByteWriter& w, const Name& in) { \
    layout_write(w, family, kOpsOf##Name, &in);             \
  }                                                         \
  inline void record_read(ByteReader& r, Name* out) {       \
    layout_read(r, family, kOpsOf##Name, out);              \
  }

#define EBUG_GEN_STRUCT_FIELD(codec, member) codec::Value member;
#define EBUG_GEN_STRUCT_ARRAY(Record, count, items, capacity) \
  CountType<array_count_wide(capacity)>::Type count;          \
  Record items[capacity];
#define EBUG_GEN_STRUCT(Name)                                        \
  struct Name {                                                      \
    EBUG_RECORD_##Name(EBUG_GEN_STRUCT_FIELD, EBUG_GEN_STRUCT_ARRAY) \
  };

#define EBUG_GEN_SCHEMA_FIELD(codec, member)         \
  hash = schema_mix_str(hash, codec::tag());         \
  hash = schema_mix_u32(hash, codec::schema_word()); \
  hash = schema_mix_str(hash, #member);
#define EBUG_GEN_SCHEMA_ARRAY(Record, count, items, capacity) \
  hash = schema_mix_str(hash, #count);                        \
  hash = schema_mix_str(hash, #items);                        \
  hash = schema_mix_u32(hash, capacity);                      \
  hash = record_schema(SchemaTag(), hash, static_cast<const Record*>(nullptr));
#define EBUG_GEN_SCHEMA(Name)                                                     \
  constexpr uint32_t record_schema(SchemaTag, uint32_t hash, const Name*) {       \
    EBUG_RECORD_##Name(EBUG_GEN_SCHEMA_FIELD, EBUG_GEN_SCHEMA_ARRAY) return hash; \
  }

// A visitor (host tools) has
//   template <class Codec, class T> void field(const char* name, T& value);
//   template <class Record, class Count, class Item>
//   void array(const char* items_name, const char* count_name, Count& count, Item* items, uint16_t capacity);
#define EBUG_GEN_VISIT_FIELD(codec, member) v.template field<codec>(#member, in.member);
#define EBUG_GEN_VISIT_ARRAY(Record, count, items, capacity) \
  v.template array<Record>(#items, #count, in.count, in.items, capacity);
#define EBUG_GEN_VISIT(Name)                                       \
  template <class V>                                               \
  void record_visit(V& v, Name& in) {                              \
    (void)v, (void)in;                                             \
    EBUG_RECORD_##Name(EBUG_GEN_VISIT_FIELD, EBUG_GEN_VISIT_ARRAY) \
  }                                                                \
  template <class V>                                               \
  void record_visit(V& v, const Name& in) {                        \
    (void)v, (void)in;                                             \
    EBUG_RECORD_##Name(EBUG_GEN_VISIT_FIELD, EBUG_GEN_VISIT_ARRAY) \
  }

// A record's ops, layout_of_<Name>::kOps (a constant: only the family table is stored).
#define EBUG_GEN_OPS_OF_FIELD(codec, member) codec::op(offsetof(Self, member)),
#define EBUG_GEN_OPS_OF_ARRAY(Record, count, items, capacity)       \
  array_count_op(offsetof(Self, count), capacity),                  \
      field_op(FieldKind::kArrayItems, offsetof(Self, items), 0, 0, \
               record_index(SchemaTag(), static_cast<const Record*>(nullptr))),
// A count member must be as wide as the count on the wire, and the capacity must fit its op.
#define EBUG_GEN_CHECK_FIELD(codec, member)
#define EBUG_GEN_CHECK_ARRAY(Record, count, items, capacity)                                            \
  static_assert(sizeof(Self::count) == (array_count_wide(capacity) ? 2u : 1u), "count width");          \
  static_assert(static_cast<uint32_t>(capacity) <= 0xFFFFu && static_cast<uint32_t>(capacity) != 0xFFu, \
                "array capacity");
// clang-format off
#define EBUG_GEN_OPS(Name)                                                                     \
  namespace layout_of_##Name {                                                                 \
  typedef Name Self;                                                                           \
  EBUG_RECORD_##Name(EBUG_GEN_CHECK_FIELD, EBUG_GEN_CHECK_ARRAY)                               \
  static_assert(EBUG_GEN_OP_COUNT(Name) <= 256, "ops of one record");                          \
  constexpr OpArray<EBUG_GEN_OP_COUNT(Name)> kOps = {{                                         \
      field_op(FieldKind::kRecord, sizeof(Self), EBUG_GEN_OP_COUNT(Name) - 1),                 \
      EBUG_RECORD_##Name(EBUG_GEN_OPS_OF_FIELD, EBUG_GEN_OPS_OF_ARRAY)}};                      \
  }
// clang-format on

// The family table: join_ops(EBUG_..._RECORDS(EBUG_GEN_FAMILY_PART) kFamilyEnd), where kFamilyEnd
// is an empty record that ends the table (the index enum counts it).
#define EBUG_GEN_FAMILY_PART(Name) layout_of_##Name::kOps,

// Core types (R(Name, CoreType) lists) reuse the same generators.
#define EBUG_GEN_CORE_TYPEDEF(Name, CoreType) typedef CoreType Name;
#define EBUG_GEN_CORE_INDEX(Name, CoreType) EBUG_GEN_INDEX(Name)
#define EBUG_GEN_CORE_DECLARE_SCHEMA(Name, CoreType) EBUG_GEN_DECLARE_SCHEMA(Name)
#define EBUG_GEN_CORE_OPS(Name, CoreType) EBUG_GEN_OPS(Name)
#define EBUG_GEN_CORE_FAMILY_PART(Name, CoreType) EBUG_GEN_FAMILY_PART(Name)
#define EBUG_GEN_CORE_SCHEMA(Name, CoreType) EBUG_GEN_SCHEMA(Name)
#define EBUG_GEN_CORE_VISIT(Name, CoreType) EBUG_GEN_VISIT(Name)

#endif
