"""Cuts a pushlab synth bag to a fuzz seed (tests/fuzz/make_corpus): two
messages a topic, images replaced by a 4x3 one, written with the given
chunk compression.  python3 cut_bag.py IN OUT none|bz2|lz4"""
import struct
import sys

import cv2
import numpy as np
import rosbag


def header_of(data):
    """The serialized std_msgs/Header at the start of a message."""
    (length,) = struct.unpack_from("<I", data, 12)
    return data[: 16 + length]


def tiny_image(datatype, data):
    header = header_of(data)
    pixels = (np.arange(12, dtype=np.uint8) * 20).reshape(3, 4)
    if datatype == "sensor_msgs/CompressedImage":
        ok, jpeg = cv2.imencode(".jpg", pixels)
        body = jpeg.tobytes()
        fmt = b"jpeg"
        return (header + struct.pack("<I", len(fmt)) + fmt +
                struct.pack("<I", len(body)) + body)
    enc = b"mono8"
    body = pixels.tobytes()
    return (header + struct.pack("<II", 3, 4) + struct.pack("<I", len(enc)) +
            enc + struct.pack("<BI", 0, 4) + struct.pack("<I", len(body)) +
            body)


def main(src, dst, compression):
    kept = {}
    with rosbag.Bag(src) as bag, rosbag.Bag(dst, "w",
                                            compression=compression) as out:
        for topic, msg, t in bag.read_messages(raw=True):
            kept[topic] = kept.get(topic, 0) + 1
            if kept[topic] > 2:
                continue
            datatype, data, md5sum, pos, pytype = msg
            if datatype.startswith("sensor_msgs/") and "Image" in datatype:
                data = tiny_image(datatype, data)
            out.write(topic, (datatype, data, md5sum, pos, pytype), t,
                      raw=True)


main(*sys.argv[1:])
