// The generators that turn a record's field list (EBUG_RECORD_<Name>(F, A), see message_defs.h)
// into a struct, its encoder and decoder, its constexpr schema hash and a visitor for host tools.
// Every record of messages.h and stock_firmware.h goes through these, so there is one encoder and
// one decoder per idea, not one per message.
#ifndef EBUG_PROTOCOL_RECORD_GEN_H
#define EBUG_PROTOCOL_RECORD_GEN_H

#include <stdint.h>

#include "ebug/protocol/byte_io.h"
#include "ebug/protocol/error.h"
#include "ebug/protocol/schema_hash.h"

namespace ebug {
namespace protocol {

struct SchemaTag {};  // brings record_schema into argument-dependent lookup for core types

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
  static void write(ByteWriter& w, const Value& v) { record_write(w, v); }
  static void read(ByteReader& r, Value* v) { record_read(r, v); }
};

// Arrays: the count (u8, or u16le when the capacity exceeds 255), then the items.
template <class Count, class Item>
void record_write_array(ByteWriter& w, Count count, const Item* items, uint16_t capacity) {
  if (count > capacity) {
    w.fail(Error::kFieldOutOfRange);
    return;
  }
  if (capacity > 255) {
    w.u16_le(count);
  } else {
    w.u8(static_cast<uint8_t>(count));
  }
  for (uint16_t i = 0; i < count && w.ok(); ++i) {
    record_write(w, items[i]);
  }
}

template <class Count, class Item>
void record_read_array(ByteReader& r, Count* count, Item* items, uint16_t capacity) {
  const uint16_t n = capacity > 255 ? r.u16_le() : r.u8();
  if (!r.ok()) {
    return;
  }
  if (n > capacity) {
    r.fail(Error::kFieldOutOfRange);
    return;
  }
  *count = static_cast<Count>(n);
  for (uint16_t i = 0; i < n && r.ok(); ++i) {
    record_read(r, &items[i]);
  }
}

}  // namespace protocol
}  // namespace ebug

// --- generators (use inside namespace ebug::protocol) ----------------------------------------------
#define EBUG_GEN_FORWARD(Name) struct Name;

#define EBUG_GEN_DECLARE_CODEC(Name)                \
  void record_write(ByteWriter& w, const Name& in); \
  void record_read(ByteReader& r, Name* out);       \
  constexpr uint32_t record_schema(SchemaTag, uint32_t hash, const Name*);

#define EBUG_GEN_STRUCT_FIELD(codec, member) codec::Value member;
#define EBUG_GEN_STRUCT_ARRAY(Record, count, items, capacity) \
  CountType<(capacity > 255)>::Type count;                    \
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

// Definitions of record_write / record_read (in one .cpp per record family).
#define EBUG_GEN_WRITE_FIELD(codec, member) codec::write(w, in.member);
#define EBUG_GEN_WRITE_ARRAY(Record, count, items, capacity) \
  record_write_array(w, in.count, in.items, capacity);
#define EBUG_GEN_READ_FIELD(codec, member) codec::read(r, &out->member);
#define EBUG_GEN_READ_ARRAY(Record, count, items, capacity) \
  record_read_array(r, &out->count, out->items, capacity);
#define EBUG_GEN_CODEC(Name)                                       \
  void record_write(ByteWriter& w, const Name& in) {               \
    (void)w, (void)in; /* a record may have no fields */           \
    EBUG_RECORD_##Name(EBUG_GEN_WRITE_FIELD, EBUG_GEN_WRITE_ARRAY) \
  }                                                                \
  void record_read(ByteReader& r, Name* out) {                     \
    (void)r, (void)out;                                            \
    EBUG_RECORD_##Name(EBUG_GEN_READ_FIELD, EBUG_GEN_READ_ARRAY)   \
  }

// Core types (R(Name, CoreType) lists) reuse the same generators.
#define EBUG_GEN_CORE_TYPEDEF(Name, CoreType) typedef CoreType Name;
#define EBUG_GEN_CORE_DECLARE_CODEC(Name, CoreType) EBUG_GEN_DECLARE_CODEC(Name)
#define EBUG_GEN_CORE_SCHEMA(Name, CoreType) EBUG_GEN_SCHEMA(Name)
#define EBUG_GEN_CORE_VISIT(Name, CoreType) EBUG_GEN_VISIT(Name)
#define EBUG_GEN_CORE_CODEC(Name, CoreType) EBUG_GEN_CODEC(Name)

#endif
