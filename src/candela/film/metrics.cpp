#include "candela/film/metrics.h"

#include "candela/core/error.h"

namespace candela::film {

namespace {
void check_sizes(const Film& image, const Film& reference, const char* what) {
    if (image.width != reference.width || image.height != reference.height ||
        image.rgb.size() != reference.rgb.size())
        throw Error(std::string(what) + ": the image is " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + ", the reference " +
                    std::to_string(reference.width) + "x" + std::to_string(reference.height));
    if (image.rgb.empty()) throw Error(std::string(what) + ": the images are empty");
}
}  // namespace

std::array<double, 3> mean_difference(const Film& image, const Film& reference) {
    check_sizes(image, reference, "mean_difference");
    std::array<double, 3> sum{0, 0, 0};
    for (size_t i = 0; i < image.rgb.size(); ++i)
        for (int c = 0; c < 3; ++c) sum[c] += double(image.rgb[i][c]) - double(reference.rgb[i][c]);
    for (double& s : sum) s /= double(image.rgb.size());
    return sum;
}

double rel_mse(const Film& image, const Film& reference, double epsilon) {
    check_sizes(image, reference, "rel_mse");
    if (!(epsilon > 0)) throw Error("rel_mse: epsilon must be positive");
    double sum = 0;
    for (size_t i = 0; i < image.rgb.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double x = image.rgb[i][c], r = reference.rgb[i][c];
            sum += (x - r) * (x - r) / (r * r + epsilon);
        }
    return sum / (3.0 * double(image.rgb.size()));
}

}  // namespace candela::film
