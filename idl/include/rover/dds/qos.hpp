#pragma once
// Turns the stack's QoS descriptions (rover/idl/topics.hpp) into Fast DDS QoS.
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "rover/idl/topics.hpp"

namespace rover::dds {

[[nodiscard]] eprosima::fastdds::dds::DataWriterQos WriterQos(const topics::QosSpec& spec);
[[nodiscard]] eprosima::fastdds::dds::DataReaderQos ReaderQos(const topics::QosSpec& spec);

}  // namespace rover::dds
