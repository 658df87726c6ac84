// Classic and 8-direction Sobel on 8-bit images with BORDER_REFLECT_101. Each source row is
// copied once into a 1-pixel padded line (a ring of three), so the inner loops read plain
// arrays without border tests and GCC vectorises them in int16 lanes.
#include "kernels/sobel.h"

#include "kernels/gaussian.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace dm642 {

namespace {

void check_src(const cv::Mat& src, const char* who) {
    if (src.empty() || src.type() != CV_8UC1) {
        throw std::invalid_argument(std::string(who) + ": src must be a non-empty CV_8UC1 image");
    }
}

// Three padded lines (rows y-1, y, y+1 of the source, reflected at the image edges), each
// w + 2 samples long, up()[0] being column -1. A ring: moving to the next row pads one new
// source row, not three.
class PaddedRows {
public:
    // src must outlive this object.
    explicit PaddedRows(const cv::Mat& src) : src_(src), w_(src.cols), buf_(3 * (w_ + 2)) {}

    void load(int y) {
        const int h = src_.rows;
        for (int i = 0; i < 3; ++i) {
            const int row = reflect_101(y - 1 + i, h);
            // Row y - 1 + i lives in slot (y - 1 + i) mod 3, so the step from y - 1 to y keeps
            // two slots and refills one (away from the borders, where reflection repeats rows).
            const int s = (y - 1 + i + 3) % 3;
            if (slot_row_[s] != row)
                fill(s, row);
            line_[i] = buf_.data() + s * (w_ + 2);
        }
    }
    const uint8_t* up() const { return line_[0]; }
    const uint8_t* mid() const { return line_[1]; }
    const uint8_t* down() const { return line_[2]; }

private:
    void fill(int slot, int row) {
        const uint8_t* s = src_.ptr<uint8_t>(row);
        uint8_t* d = buf_.data() + slot * (w_ + 2);
        std::copy(s, s + w_, d + 1);
        d[0] = s[reflect_101(-1, w_)];
        d[w_ + 1] = s[reflect_101(w_, w_)];
        slot_row_[slot] = row;
    }

    const cv::Mat& src_;
    int w_;
    std::vector<uint8_t> buf_;
    int slot_row_[3] = {-1, -1, -1};
    const uint8_t* line_[3] = {nullptr, nullptr, nullptr};
};

// Reuses out's buffer when it has the right size and type, so repeated calls do not pay for
// fresh pages; but never src's buffer, which is still being read (the caller's src header is
// held in a local copy, so even out being the very same cv::Mat as src is safe).
void prepare_output(cv::Mat& out, const cv::Mat& src, int type) {
    if (out.datastart != nullptr && out.datastart == src.datastart)
        out.release();
    out.create(src.rows, src.cols, type);
}

}  // namespace

void sobel_classic(const cv::Mat& src_in, cv::Mat& gx, cv::Mat& gy) {
    check_src(src_in, "sobel_classic");
    if (&gx == &gy)
        throw std::invalid_argument("sobel_classic: gx and gy must be distinct");
    const cv::Mat src = src_in;
    const int w = src.cols;
    const int h = src.rows;
    prepare_output(gx, src, CV_16SC1);
    prepare_output(gy, src, CV_16SC1);
    PaddedRows rows(src);
    for (int y = 0; y < h; ++y) {
        rows.load(y);
        const uint8_t* up = rows.up();
        const uint8_t* mid = rows.mid();
        const uint8_t* dn = rows.down();
        int16_t* px = gx.ptr<int16_t>(y);
        int16_t* py = gy.ptr<int16_t>(y);
        for (int x = 0; x < w; ++x) {
            const int16_t a = up[x], b = up[x + 1], c = up[x + 2];
            const int16_t d = mid[x], f = mid[x + 2];
            const int16_t g = dn[x], hh = dn[x + 1], i = dn[x + 2];
            px[x] = static_cast<int16_t>((c + 2 * f + i) - (a + 2 * d + g));
            py[x] = static_cast<int16_t>((g + 2 * hh + i) - (a + 2 * b + c));
        }
    }
}

const std::array<DirectionalMask, 8>& directional_masks() {
    // Built, not typed in: the ring of the 8 outer positions, counter-clockwise from the
    // right-hand neighbour as seen on screen (row 0 at the top), carries the 0-degree mask's
    // coefficients 2, 1, 0, -1, -2, -1, 0, 1; mask k is that ring turned k steps.
    static const std::array<DirectionalMask, 8> masks = [] {
        constexpr int ring_row[8] = {1, 0, 0, 0, 1, 2, 2, 2};
        constexpr int ring_col[8] = {2, 2, 1, 0, 0, 0, 1, 2};
        constexpr int ring_coef[8] = {2, 1, 0, -1, -2, -1, 0, 1};
        std::array<DirectionalMask, 8> m{};
        for (int k = 0; k < 8; ++k) {
            m[k][1][1] = 0;
            for (int p = 0; p < 8; ++p)
                m[k][ring_row[p]][ring_col[p]] = ring_coef[(p - k + 8) % 8];
        }
        return m;
    }();
    return masks;
}

void sobel_8dir(const cv::Mat& src_in, cv::Mat& magnitude, cv::Mat& direction) {
    check_src(src_in, "sobel_8dir");
    if (&magnitude == &direction) {
        throw std::invalid_argument("sobel_8dir: magnitude and direction must be distinct");
    }
    const cv::Mat src = src_in;
    const int w = src.cols;
    const int h = src.rows;
    prepare_output(magnitude, src, CV_16UC1);
    prepare_output(direction, src, CV_8UC1);
    PaddedRows rows(src);
    for (int y = 0; y < h; ++y) {
        rows.load(y);
        const uint8_t* up = rows.up();
        const uint8_t* mid = rows.mid();
        const uint8_t* dn = rows.down();
        uint16_t* pm = magnitude.ptr<uint16_t>(y);
        uint8_t* pd = direction.ptr<uint8_t>(y);
        for (int x = 0; x < w; ++x) {
            // Neighbourhood  a b c / d . f / g h i. With u = f - d, v = b - h, p = c - g,
            // q = a - i the four independent responses (masks 0..3) share these differences;
            // masks 4..7 are their negatives (mask k+4 = -mask k).
            const int16_t a = up[x], b = up[x + 1], c = up[x + 2];
            const int16_t d = mid[x], f = mid[x + 2];
            const int16_t g = dn[x], hh = dn[x + 1], i = dn[x + 2];
            const int16_t u = static_cast<int16_t>(f - d);
            const int16_t v = static_cast<int16_t>(b - hh);
            const int16_t p = static_cast<int16_t>(c - g);
            const int16_t q = static_cast<int16_t>(a - i);
            const int16_t r0 = static_cast<int16_t>(p - q + 2 * u);
            const int16_t r1 = static_cast<int16_t>(u + v + 2 * p);
            const int16_t r2 = static_cast<int16_t>(p + q + 2 * v);
            const int16_t r3 = static_cast<int16_t>(v - u + 2 * q);
            // The largest of the 8 responses is max |r0..r3|; the direction is the lowest index
            // holding it: a k < 4 with r_k == best beats any k + 4 with r_k == -best, and lower
            // k beats higher, hence the assignments from index 7 down to 0 (the last match
            // wins). All eight tie at 0 on flat regions: direction 0.
            const int16_t m01 = std::max(std::max(r0, static_cast<int16_t>(-r0)),
                                         std::max(r1, static_cast<int16_t>(-r1)));
            const int16_t m23 = std::max(std::max(r2, static_cast<int16_t>(-r2)),
                                         std::max(r3, static_cast<int16_t>(-r3)));
            const int16_t best = std::max(m01, m23);
            const int16_t nbest = static_cast<int16_t>(-best);
            int16_t k = 0;
            k = r3 == nbest ? 7 : k;
            k = r2 == nbest ? 6 : k;
            k = r1 == nbest ? 5 : k;
            k = r0 == nbest ? 4 : k;
            k = r3 == best ? 3 : k;
            k = r2 == best ? 2 : k;
            k = r1 == best ? 1 : k;
            k = r0 == best ? 0 : k;
            pm[x] = static_cast<uint16_t>(best);
            pd[x] = static_cast<uint8_t>(k);
        }
    }
}

}  // namespace dm642
