#include "onednn_net.h"

#include <map>
#include <mutex>
#include <oneapi/dnnl/dnnl.hpp>
#include <opencv2/dnn/all_layers.hpp>
#include <unordered_map>
#include <vector>

// Debian's oneDNN runs on GNU OpenMP; its thread count is the calling thread's OpenMP setting.
// Declared here rather than through <omp.h> so that a clang build (the sanitize preset) sets the
// runtime oneDNN uses, not its own.
extern "C" void omp_set_num_threads(int);

namespace vgrasp {

namespace {

using dnnl::memory;
using Tag = memory::format_tag;

// One layer of the chain as OpenCV read it. A ReLU is folded into the layer before it.
struct Layer {
  enum Kind { Conv, MaxPool, Dense } kind;
  cv::Mat w, b;  // Conv: [out][in][kh][kw], [out]; Dense: [out][in], [out]
  memory::dims kernel, stride, pad_l, pad_r;
  bool relu = false;
  bool spatial_in = false;  // Dense: its input is an image (flattened), not a vector
  // Shapes: input and output (C, H, W; H = W = 1 after a dense layer).
  memory::dim c_in = 0, h_in = 0, w_in = 0, c_out = 0, h_out = 0, w_out = 0;
};

memory::dims to_dims(const std::vector<size_t>& v) {
  memory::dims d;
  for (size_t x : v) d.push_back(static_cast<memory::dim>(x));
  return d;
}

void set_window(Layer& y, const std::vector<size_t>& kernel, const std::vector<size_t>& stride,
                const std::vector<size_t>& pad_l, const std::vector<size_t>& pad_r) {
  y.kernel = to_dims(kernel);
  y.stride = to_dims(stride);
  y.pad_l = to_dims(pad_l);
  y.pad_r = to_dims(pad_r);
}

// The chain's layers in order, or a reason it is not one this runtime runs.
bool read_chain(cv::dnn::Net& net, int channels, int pixels, std::vector<Layer>& out,
                std::string& why) {
  memory::dim c = channels, h = pixels, w = pixels;
  bool flat = false;
  for (const cv::String& name : net.getLayerNames()) {
    const cv::Ptr<cv::dnn::Layer> l = net.getLayer(net.getLayerId(name));
    const std::string& type = l->type;
    if (type == "Identity" || type == "Flatten") continue;
    if (type == "ReLU") {
      auto* r = dynamic_cast<cv::dnn::ReLULayer*>(l.get());
      if (!r || r->negativeSlope != 0.f || out.empty() || out.back().kind == Layer::MaxPool ||
          out.back().relu) {
        why = "a ReLU not after a convolution or dense layer";
        return false;
      }
      out.back().relu = true;
      continue;
    }
    Layer y;
    y.c_in = c, y.h_in = h, y.w_in = w;
    if (type == "Convolution") {
      auto* cl = dynamic_cast<cv::dnn::BaseConvolutionLayer*>(l.get());
      if (!cl || flat || l->blobs.size() != 2 || l->blobs[0].dims != 4 ||
          l->blobs[0].size[1] != c || cl->kernel_size.size() != 2 || !cl->padMode.empty()) {
        why = "a convolution other than plain 2-D";
        return false;
      }
      for (size_t d : cl->dilations)
        if (d != 1) {
          why = "a dilated convolution";
          return false;
        }
      y.kind = Layer::Conv;
      set_window(y, cl->kernel_size, cl->strides, cl->pads_begin, cl->pads_end);
      y.c_out = l->blobs[0].size[0];
    } else if (type == "Pooling") {
      auto* pl = dynamic_cast<cv::dnn::PoolingLayer*>(l.get());
      // OpenCV's pooling type 0 is MAX.
      if (!pl || flat || pl->type != 0 || pl->globalPooling || pl->ceilMode ||
          pl->kernel_size.size() != 2 || !pl->padMode.empty()) {
        why = "a pooling other than plain 2-D max";
        return false;
      }
      y.kind = Layer::MaxPool;
      set_window(y, pl->kernel_size, pl->strides, pl->pads_begin, pl->pads_end);
      y.c_out = c;
    } else if (type == "InnerProduct") {
      if (l->blobs.size() != 2 || l->blobs[0].dims != 2 || l->blobs[0].size[1] != c * h * w) {
        why = "a dense layer of another input size";
        return false;
      }
      y.kind = Layer::Dense;
      y.spatial_in = !flat;
      y.c_out = l->blobs[0].size[0];
      y.h_out = y.w_out = 1;
      flat = true;
    } else {
      why = "a layer of type " + type;
      return false;
    }
    if (y.kind != Layer::Dense) {
      if (y.stride.size() != 2 || y.pad_l.size() != 2 || y.pad_r.size() != 2) {
        why = "a 2-D layer without 2-D strides and pads";
        return false;
      }
      y.h_out = (h + y.pad_l[0] + y.pad_r[0] - y.kernel[0]) / y.stride[0] + 1;
      y.w_out = (w + y.pad_l[1] + y.pad_r[1] - y.kernel[1]) / y.stride[1] + 1;
      if (y.h_out < 1 || y.w_out < 1) {
        why = "a layer larger than its input";
        return false;
      }
    }
    if (!l->blobs.empty()) {
      y.w = l->blobs[0];
      y.b = l->blobs[1];
      if (y.b.total() != static_cast<size_t>(y.c_out) || y.w.type() != CV_32F ||
          y.b.type() != CV_32F) {
        why = "weights that are not 32-bit floats of the layer's size";
        return false;
      }
    }
    c = y.c_out, h = y.h_out, w = y.w_out;
    out.push_back(std::move(y));
  }
  if (out.empty() || out.back().kind != Layer::Dense) {
    why = "no dense layer at the end";
    return false;
  }
  return true;
}

}  // namespace

struct OnednnNet::Impl {
  dnnl::engine eng{dnnl::engine::kind::cpu, 0};
  std::vector<Layer> layers;
  // The layers' weights and biases in OpenCV's layout, and reordered into each layout a
  // primitive asked for (batch sizes share them when the layouts agree: the dense layer's 14 MB
  // once, not once per size).
  std::vector<memory> user_w, user_b;
  std::vector<std::vector<memory>> laid_w;

  struct Step {
    dnnl::primitive prim;
    std::unordered_map<int, memory> args;
  };
  // The primitives for one batch size, with their activations.
  struct Plan {
    memory src_user, src, dst, dst_user;
    Step in, out;  // the layout changes into the first layer and out of the last
    bool reorder_in = false, reorder_out = false;
    std::vector<Step> steps;
  };
  mutable std::mutex mutex;  // guards `plans` and `laid_w`, not a plan's execution
  mutable std::map<std::pair<int, int>, Plan> plans;  // by (batch size, slot)

  memory weights_as(size_t i, const memory::desc& d) {
    for (const memory& m : laid_w[i])
      if (m.get_desc() == d) return m;
    memory m(d, eng);
    dnnl::stream s(eng);
    dnnl::reorder(user_w[i], m).execute(s, user_w[i], m);
    s.wait();
    laid_w[i].push_back(m);
    return m;
  }

  Step reorder_step(const memory& from, const memory& to) const {
    dnnl::primitive_attr attr;
    attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
    const dnnl::reorder::primitive_desc pd(from, to, attr);
    Step st;
    st.prim = dnnl::reorder(pd);
    st.args = {{DNNL_ARG_FROM, from},
               {DNNL_ARG_TO, to},
               {DNNL_ARG_SCRATCHPAD, memory(pd.scratchpad_desc(), eng)}};
    return st;
  }

  Plan make_plan(int n) {
    using namespace dnnl;
    const auto any = [](const memory::dims& d) {
      return memory::desc(d, memory::data_type::f32, Tag::any);
    };
    const auto bias_d = [](memory::dim c) {
      return memory::desc({c}, memory::data_type::f32, Tag::x);
    };
    Plan p;
    const Layer& first = layers.front();
    p.src_user = memory(
        {{n, first.c_in, first.h_in, first.w_in}, memory::data_type::f32, Tag::nchw}, eng, nullptr);
    memory::desc cur = p.src_user.get_desc();
    bool first_compute = true;
    memory cur_mem;
    for (size_t i = 0; i < layers.size(); ++i) {
      const Layer& y = layers[i];
      primitive_attr attr;
      attr.set_scratchpad_mode(scratchpad_mode::user);  // per plan: slots run concurrently
      if (y.relu) {
        post_ops po;
        po.append_eltwise(1.f, algorithm::eltwise_relu, 0.f, 0.f);
        attr.set_post_ops(po);
      }
      Step st;
      memory::desc src_d = cur, dst_d;
      if (y.kind == Layer::Conv) {
        const memory::dims out_d{n, y.c_out, y.h_out, y.w_out};
        const memory::dims w_d{y.c_out, y.c_in, y.kernel[0], y.kernel[1]};
        convolution_forward::desc d(prop_kind::forward_inference, algorithm::convolution_direct,
                                    first_compute ? any(cur.dims()) : cur, any(w_d),
                                    bias_d(y.c_out), any(out_d), y.stride, y.pad_l, y.pad_r);
        convolution_forward::primitive_desc pd(d, attr, eng);
        src_d = pd.src_desc();
        dst_d = pd.dst_desc();
        st.prim = convolution_forward(pd);
        st.args[DNNL_ARG_SCRATCHPAD] = memory(pd.scratchpad_desc(), eng);
        st.args[DNNL_ARG_WEIGHTS] = weights_as(i, pd.weights_desc());
        st.args[DNNL_ARG_BIAS] = user_b[i];
      } else if (y.kind == Layer::MaxPool) {
        const memory::dims out_d{n, y.c_out, y.h_out, y.w_out};
        pooling_forward::desc d(
            prop_kind::forward_inference, algorithm::pooling_max,
            first_compute ? memory::desc(cur.dims(), memory::data_type::f32, Tag::nchw) : cur,
            any(out_d), y.stride, y.kernel, y.pad_l, y.pad_r);
        pooling_forward::primitive_desc pd(d, attr, eng);
        src_d = pd.src_desc();
        dst_d = pd.dst_desc();
        st.prim = pooling_forward(pd);
        st.args[DNNL_ARG_SCRATCHPAD] = memory(pd.scratchpad_desc(), eng);
      } else {
        const memory::dims w_d = y.spatial_in ? memory::dims{y.c_out, y.c_in, y.h_in, y.w_in}
                                              : memory::dims{y.c_out, y.c_in};
        inner_product_forward::desc d(prop_kind::forward_inference,
                                      first_compute ? any(cur.dims()) : cur, any(w_d),
                                      bias_d(y.c_out), any({n, y.c_out}));
        inner_product_forward::primitive_desc pd(d, attr, eng);
        src_d = pd.src_desc();
        dst_d = pd.dst_desc();
        st.prim = inner_product_forward(pd);
        st.args[DNNL_ARG_SCRATCHPAD] = memory(pd.scratchpad_desc(), eng);
        st.args[DNNL_ARG_WEIGHTS] = weights_as(i, pd.weights_desc());
        st.args[DNNL_ARG_BIAS] = user_b[i];
      }
      if (first_compute) {
        p.reorder_in = src_d != p.src_user.get_desc();
        p.src = p.reorder_in ? memory(src_d, eng) : p.src_user;
        if (p.reorder_in) p.in = reorder_step(p.src_user, p.src);
        cur_mem = p.src;
        first_compute = false;
      }
      st.args[DNNL_ARG_SRC] = cur_mem;
      cur_mem = memory(dst_d, eng);
      st.args[DNNL_ARG_DST] = cur_mem;
      cur = dst_d;
      p.steps.push_back(std::move(st));
    }
    p.dst = cur_mem;
    p.dst_user = memory({{n, layers.back().c_out}, memory::data_type::f32, Tag::nc}, eng, nullptr);
    p.reorder_out = p.dst.get_desc() != p.dst_user.get_desc();
    if (p.reorder_out)
      p.out = reorder_step(p.dst, p.dst_user);
    else  // the last layer writes the caller's logits
      p.steps.back().args[DNNL_ARG_DST] = p.dst = p.dst_user;
    return p;
  }
};

OnednnNet::OnednnNet(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OnednnNet::~OnednnNet() = default;

std::unique_ptr<OnednnNet> OnednnNet::from(cv::dnn::Net& net, int channels, int pixels,
                                           std::string& why) {
  auto impl = std::make_unique<Impl>();
  if (!read_chain(net, channels, pixels, impl->layers, why)) return nullptr;
  for (const Layer& y : impl->layers) {
    if (y.kind == Layer::MaxPool) {
      impl->user_w.emplace_back();
      impl->user_b.emplace_back();
    } else {
      const memory::dims w_d = y.kind == Layer::Conv
                                   ? memory::dims{y.c_out, y.c_in, y.kernel[0], y.kernel[1]}
                               : y.spatial_in ? memory::dims{y.c_out, y.c_in, y.h_in, y.w_in}
                                              : memory::dims{y.c_out, y.c_in};
      const Tag t = w_d.size() == 4 ? Tag::oihw : Tag::oi;
      // OpenCV's blobs outlive the net's use here only through these copies.
      memory w({w_d, memory::data_type::f32, t}, impl->eng);
      std::copy(y.w.ptr<float>(), y.w.ptr<float>() + y.w.total(),
                static_cast<float*>(w.get_data_handle()));
      memory b({{y.c_out}, memory::data_type::f32, Tag::x}, impl->eng);
      std::copy(y.b.ptr<float>(), y.b.ptr<float>() + y.b.total(),
                static_cast<float*>(b.get_data_handle()));
      impl->user_w.push_back(w);
      impl->user_b.push_back(b);
    }
  }
  impl->laid_w.resize(impl->layers.size());
  return std::unique_ptr<OnednnNet>(new OnednnNet(std::move(impl)));
}

int OnednnNet::outputs() const { return static_cast<int>(impl_->layers.back().c_out); }

void OnednnNet::forward(const float* images, int n, float* logits, int threads, int slot) const {
  Impl::Plan* plan;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    auto it = impl_->plans.find({n, slot});
    if (it == impl_->plans.end())
      it = impl_->plans.emplace(std::make_pair(n, slot), impl_->make_plan(n)).first;
    plan = &it->second;  // map nodes stay put
  }
  Impl::Plan& p = *plan;
  omp_set_num_threads(std::max(1, threads));
  dnnl::stream s(impl_->eng);
  p.src_user.set_data_handle(const_cast<float*>(images));
  p.dst_user.set_data_handle(logits);
  if (p.reorder_in) p.in.prim.execute(s, p.in.args);
  for (Impl::Step& st : p.steps) st.prim.execute(s, st.args);
  if (p.reorder_out) p.out.prim.execute(s, p.out.args);
  s.wait();
}

}  // namespace vgrasp
