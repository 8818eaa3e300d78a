#include "engine/edit/history_delta.h"

#include <algorithm>
#include <cstring>

namespace lapedit {
namespace {

// Bitwise equality: what undo must restore is the same bits, not an equal value.
template <class T>
bool same_bits(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool same(int a, int b) {
    return a == b;
}

bool same(const Anchor& a, const Anchor& b) {
    return a.vertex == b.vertex && a.kind == b.kind && same_bits(a.target, b.target);
}

bool same(const Group& a, const Group& b) {
    return a.id == b.id && a.kind == b.kind && a.shown == b.shown && a.name == b.name &&
           same_bits(a.affine, b.affine) && same_bits(a.colour, b.colour) &&
           a.vertices == b.vertices;
}

template <class T>
Splice<T> diff(const std::vector<T>& older, const std::vector<T>& newer) {
    const size_t n = std::min(older.size(), newer.size());
    size_t prefix = 0;
    while (prefix < n && same(older[prefix], newer[prefix]))
        ++prefix;
    size_t suffix = 0;
    while (suffix < n - prefix &&
           same(older[older.size() - 1 - suffix], newer[newer.size() - 1 - suffix]))
        ++suffix;
    Splice<T> s;
    s.at = prefix;
    s.before.assign(older.begin() + prefix, older.end() - suffix);
    s.after.assign(newer.begin() + prefix, newer.end() - suffix);
    return s;
}

template <class T>
void splice(std::vector<T>& list, size_t at, const std::vector<T>& out, const std::vector<T>& in) {
    if (out.empty() && in.empty())
        return;
    const auto first = list.begin() + at;
    if (out.size() == in.size()) {
        std::copy(in.begin(), in.end(), first);
        return;
    }
    list.erase(first, first + out.size());
    list.insert(list.begin() + at, in.begin(), in.end());
}

template <class T>
size_t bytes(const Splice<T>& s) {
    return (s.before.capacity() + s.after.capacity()) * sizeof(T);
}

size_t group_bytes(const std::vector<Group>& groups) {
    size_t n = 0;
    for (const Group& g : groups)
        n += g.vertices.capacity() * sizeof(int) + g.name.capacity();
    return n;
}

template <class T>
void release(std::vector<T>& v) {
    std::vector<T>().swap(v);
}

}  // namespace

size_t ListsDelta::bytes() const {
    return lapedit::bytes(anchors) + lapedit::bytes(groups) + group_bytes(groups.before) +
           group_bytes(groups.after) + lapedit::bytes(selection) + lapedit::bytes(roi);
}

ListsDelta diff_lists(const Document& older, const Document& newer) {
    ListsDelta d;
    d.anchors = diff(older.anchors, newer.anchors);
    d.groups = diff(older.groups, newer.groups);
    d.selection = diff(older.selection, newer.selection);
    d.roi = diff(older.roi, newer.roi);
    return d;
}

void apply_forward(const ListsDelta& d, Document& doc) {
    splice(doc.anchors, d.anchors.at, d.anchors.before, d.anchors.after);
    splice(doc.groups, d.groups.at, d.groups.before, d.groups.after);
    splice(doc.selection, d.selection.at, d.selection.before, d.selection.after);
    splice(doc.roi, d.roi.at, d.roi.before, d.roi.after);
}

void apply_backward(const ListsDelta& d, Document& doc) {
    splice(doc.anchors, d.anchors.at, d.anchors.after, d.anchors.before);
    splice(doc.groups, d.groups.at, d.groups.after, d.groups.before);
    splice(doc.selection, d.selection.at, d.selection.after, d.selection.before);
    splice(doc.roi, d.roi.at, d.roi.after, d.roi.before);
}

void strip_lists(Document& doc) {
    release(doc.anchors);
    release(doc.groups);
    release(doc.selection);
    release(doc.roi);
}

void move_lists(Document& from, Document& to) {
    to.anchors = std::move(from.anchors);
    to.groups = std::move(from.groups);
    to.selection = std::move(from.selection);
    to.roi = std::move(from.roi);
    strip_lists(from);
}

}  // namespace lapedit
