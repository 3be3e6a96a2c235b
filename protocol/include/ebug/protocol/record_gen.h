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

// Arrays: the count (u8, or u16le when the capacity exceeds 255), then the items. The loops are
// shared by every array (items passed by address and size); only the per-item call is typed.
typedef void (*ItemWriter)(ByteWriter& w, const void* item);
typedef void (*ItemReader)(ByteReader& r, void* item);
void write_items(ByteWriter& w, uint16_t count, const void* items, uint16_t item_size, uint16_t capacity,
                 ItemWriter write);
// Returns the count read (0 on error).
uint16_t read_items(ByteReader& r, void* items, uint16_t item_size, uint16_t capacity, ItemReader read);

template <class Item>
void write_one(ByteWriter& w, const void* item) {
  record_write(w, *static_cast<const Item*>(item));
}
template <class Item>
void read_one(ByteReader& r, void* item) {
  record_read(r, static_cast<Item*>(item));
}

template <class Count, class Item>
void record_write_array(ByteWriter& w, Count count, const Item* items, uint16_t capacity) {
  write_items(w, count, items, sizeof(Item), capacity, write_one<Item>);
}

template <class Count, class Item>
void record_read_array(ByteReader& r, Count* count, Item* items, uint16_t capacity) {
  *count = static_cast<Count>(read_items(r, items, sizeof(Item), capacity, read_one<Item>));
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
