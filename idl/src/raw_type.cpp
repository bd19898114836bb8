#include "rover/dds/raw_type.hpp"

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/utils/md5.h>

#include <algorithm>
#include <cstring>

namespace rover::dds {
namespace rtps = eprosima::fastrtps::rtps;

namespace {
// A nominal size: with DYNAMIC_RESERVE memory (what the bridge uses) payloads are
// allocated per sample at their real size, so this only seeds the pools.
constexpr std::uint32_t kNominalTypeSize = 1024;
}  // namespace

RawType::RawType(const std::string& type_name, bool keyed) {
  setName(type_name.c_str());
  m_typeSize = kNominalTypeSize;
  m_isGetKeyDefined = keyed;
  if (keyed) typed_ = MakeKnownTypeSupport(type_name);
}

RawType::~RawType() = default;

bool RawType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const auto* sample = static_cast<const RawSample*>(data);
  const auto size = static_cast<std::uint32_t>(sample->bytes.size());
  if (size < 4 || size > payload->max_size) return false;
  std::memcpy(payload->data, sample->bytes.data(), size);
  payload->length = size;
  // Byte 1 of the encapsulation header: 0x01 = little endian (CDR_LE / PL_CDR_LE).
  payload->encapsulation = (std::to_integer<std::uint8_t>(sample->bytes[1]) & 1u) != 0 ? CDR_LE : CDR_BE;
  return true;
}

bool RawType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto* sample = static_cast<RawSample*>(data);
  const auto* begin = reinterpret_cast<const std::byte*>(payload->data);
  sample->bytes.assign(begin, begin + payload->length);
  return true;
}

std::function<uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  const auto* sample = static_cast<const RawSample*>(data);
  return [sample]() { return static_cast<uint32_t>(sample->bytes.size()); };
}

void* RawType::createData() { return new RawSample(); }

void RawType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawType::getKey(void* data, rtps::InstanceHandle_t* handle, bool force_md5) {
  if (!m_isGetKeyDefined) return false;
  const auto* sample = static_cast<const RawSample*>(data);
  if (typed_ != nullptr) {
    // The contract's type: deserialize a copy and let the generated code compute the
    // key exactly as the original writer did.
    rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(sample->bytes.size()));
    std::memcpy(payload.data, sample->bytes.data(), sample->bytes.size());
    payload.length = static_cast<std::uint32_t>(sample->bytes.size());
    std::lock_guard<std::mutex> lock(typed_mutex_);
    void* typed_data = typed_->createData();
    bool ok = false;
    try {
      ok = typed_->deserialize(&payload, typed_data) && typed_->getKey(typed_data, handle, force_md5);
    } catch (...) {
      ok = false;  // a payload that does not decode: fall through to the byte hash
    }
    typed_->deleteData(typed_data);
    if (ok) return true;
  }
  // A keyed type we cannot decode: we do not know which members are the key, so the
  // instance handle is the MD5 of the whole payload. Every distinct sample becomes its
  // own instance: right for KEEP_ALL playback, but a KEEP_LAST late joiner sees one
  // sample per distinct payload instead of one per real instance.
  MD5 md5;
  md5.init();
  md5.update(reinterpret_cast<const unsigned char*>(sample->bytes.data()),
             static_cast<unsigned int>(sample->bytes.size()));
  md5.finalize();
  for (std::size_t i = 0; i < 16; ++i) handle->value[i] = md5.digest[i];
  return true;
}

}  // namespace rover::dds
